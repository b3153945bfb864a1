"""The biped of a URDF as a MuJoCo model (MJCF), for tests that hold biped7 against MuJoCo: the
same planar tree, its base the torso with slides along x and z and a hinge about +y (biped7's
q[0:3] = base_x, base_z, base_pitch), each revolute joint a hinge about its URDF axis, each
link's mass, centre of mass and inertia as the URDF gives them, and each fixed child (the heel,
the toe, the sole) a site. No geometry and no contacts yet: what it compares is the rigid-body
dynamics. Test-only: biped7 never needs MuJoCo.

    python tools/mujoco/urdf_to_mjcf.py urdf/biped7.urdf [GRAVITY] > biped7.xml
"""
import sys
import xml.etree.ElementTree as ET


def _numbers(element, attribute, count=3):
    text = element.get(attribute) if element is not None else None
    values = [float(v) for v in text.split()] if text else [0.0] * count
    if len(values) != count:
        raise ValueError(f"{attribute}={text!r}: expected {count} numbers")
    return values


def _text(values):
    return " ".join(repr(float(v)) for v in values)


def _origin(joint):
    origin = joint.find("origin")
    if any(_numbers(origin, "rpy")):
        raise ValueError(f"joint {joint.get('name')}: a rotated origin (rpy) is not planar as biped7 reads it")
    return _numbers(origin, "xyz")


def mjcf(urdf_path, gravity=9.81):
    """The MJCF text of the URDF at `urdf_path` under gravity `gravity` [m/s^2] along -z."""
    robot = ET.parse(urdf_path).getroot()
    links = {link.get("name"): link for link in robot.findall("link")}
    children = {}
    for joint in robot.findall("joint"):
        children.setdefault(joint.find("parent").get("link"), []).append(joint)
    child_links = {joint.find("child").get("link") for joint in robot.findall("joint")}
    roots = [name for name in links if name not in child_links]
    if len(roots) != 1:
        raise ValueError(f"{urdf_path}: {len(roots)} root links ({roots}): a biped has one, the torso")

    def inertial(link):
        i = link.find("inertial")
        if i is None or i.find("mass") is None:
            return []
        inertia = i.find("inertia")
        full = [float(inertia.get(k, "0")) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
        return [f'<inertial pos="{_text(_numbers(i.find("origin"), "xyz"))}" mass="{float(i.find("mass").get("value"))!r}" '
                f'fullinertia="{_text(full)}"/>']

    def body(name, joint, indent):
        position = _origin(joint) if joint is not None else [0.0, 0.0, 0.0]
        lines = [f'<body name="{name}" pos="{_text(position)}">']
        if joint is None:  # the floating base, planar
            lines += ['  <joint name="base_x" type="slide" axis="1 0 0"/>',
                      '  <joint name="base_z" type="slide" axis="0 0 1"/>',
                      '  <joint name="base_pitch" type="hinge" axis="0 1 0"/>']
        else:
            lines.append(f'  <joint name="{joint.get("name")}" type="hinge" axis="{_text(_numbers(joint.find("axis"), "xyz"))}"/>')
        lines += ["  " + line for line in inertial(links[name])]
        for child in children.get(name, []):
            child_name = child.find("child").get("link")
            if child.get("type") == "fixed":
                lines.append(f'  <site name="{child_name}" pos="{_text(_origin(child))}"/>')
            elif child.get("type") in ("revolute", "continuous"):
                lines += ["  " + line for line in body(child_name, child, indent)]
            else:
                raise ValueError(f"joint {child.get('name')}: type {child.get('type')!r} is not planar as biped7 reads it")
        lines.append("</body>")
        return lines

    lines = [f'<mujoco model="{robot.get("name", "biped7")}">',
             '  <compiler angle="radian" boundmass="0" boundinertia="0"/>',
             f'  <option gravity="0 0 {-float(gravity)!r}"/>',
             "  <worldbody>"]
    lines += ["    " + line for line in body(roots[0], None, "")]
    lines += ["  </worldbody>", "</mujoco>"]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__.strip().splitlines()[-1].strip())
    sys.stdout.write(mjcf(sys.argv[1], float(sys.argv[2]) if len(sys.argv) == 3 else 9.81))
