"""The biped of a URDF as a MuJoCo model (MJCF), for tests that hold biped7 against MuJoCo: the
same planar tree, its base the torso with slides along x and z and a hinge about +y (biped7's
q[0:3] = base_x, base_z, base_pitch), each revolute joint a hinge about its URDF axis, each
link's mass, centre of mass and inertia as the URDF gives them, and each fixed child (the heel,
the toe, the sole) a site. Without contacts (the default) that is all: what it compares is the
rigid-body dynamics. With contacts (`--contacts`, or contacts=Contacts(...)): a level ground
plane at z = 0, a small sphere on each foot's heel and toe (its lowest point on the point, along
the foot's sole normal) that collides with the ground only, Coulomb friction on an elliptic
cone, and a motor on each revolute joint (τ = ctrl). Test-only: biped7 never needs MuJoCo.

    python tools/mujoco/urdf_to_mjcf.py urdf/biped7.urdf [GRAVITY] [--contacts] > biped7.xml
"""
import dataclasses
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


@dataclasses.dataclass(frozen=True)
class Contacts:
    """The soft contacts of the feet with the ground. MuJoCo's contacts are soft: a contact's
    force follows a spring-damper of time constant `timeconst` and damping ratio `dampratio`
    (solref) on its penetration, so a point under load sinks a little and a touchdown takes
    a few time constants instead of the rigid plant's instant impact."""
    friction: float = 1.0       # Coulomb coefficient, as biped7's `friction`
    radius: float = 0.002       # [m] of the heel and toe spheres
    timestep: float = 0.0002    # [s] MuJoCo's integration step
    timeconst: float = 0.002    # [s] solref's time constant (at least twice the step)
    dampratio: float = 1.0      # solref's damping ratio (1: critically damped, no bounce)


def mjcf(urdf_path, gravity=9.81, contacts=None):
    """The MJCF text of the URDF at `urdf_path` under gravity `gravity` [m/s^2] along -z; with
    `contacts` (a Contacts) also the ground, the feet's contact spheres and the joint motors."""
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

    def foot_spheres(name):
        # A foot is a link with fixed children *_heel and *_toe; each sphere's centre sits a
        # radius above its point along the sole's normal (the heel-to-toe direction turned +90
        # degrees about +y, up for a flat foot), so that the sphere touches where the point does.
        fixed = {j.find("child").get("link"): _origin(j) for j in children.get(name, []) if j.get("type") == "fixed"}
        heel = next((p for n, p in fixed.items() if n.endswith("heel")), None)
        toe = next((p for n, p in fixed.items() if n.endswith("toe")), None)
        if heel is None or toe is None:
            return []
        tx, tz = toe[0] - heel[0], toe[2] - heel[2]
        norm = (tx * tx + tz * tz) ** 0.5
        nx, nz = -tz / norm, tx / norm
        r = contacts.radius
        return [f'<geom name="{n}" type="sphere" size="{r!r}" pos="{_text([p[0] + r * nx, p[1], p[2] + r * nz])}" '
                f'contype="1" conaffinity="0" condim="3" friction="{contacts.friction!r} 0 0" '
                f'solref="{contacts.timeconst!r} {contacts.dampratio!r}"/>'
                for n, p in fixed.items() if n.endswith("heel") or n.endswith("toe")]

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
        if contacts is not None:
            lines += ["  " + line for line in foot_spheres(name)]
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

    option = f'gravity="0 0 {-float(gravity)!r}"'
    if contacts is not None:
        option += f' timestep="{contacts.timestep!r}" cone="elliptic"'
    lines = [f'<mujoco model="{robot.get("name", "biped7")}">',
             '  <compiler angle="radian" boundmass="0" boundinertia="0"/>',
             f'  <option {option}/>',
             "  <worldbody>"]
    if contacts is not None:
        lines.append('    <geom name="ground" type="plane" size="0 0 1" contype="0" conaffinity="1"/>')
    lines += ["    " + line for line in body(roots[0], None, "")]
    lines.append("  </worldbody>")
    if contacts is not None:
        revolute = [j.get("name") for j in robot.findall("joint") if j.get("type") in ("revolute", "continuous")]
        lines.append("  <actuator>")
        lines += [f'    <motor name="{j}" joint="{j}" gear="1" ctrllimited="false"/>' for j in revolute]
        lines.append("  </actuator>")
    lines.append("</mujoco>")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--contacts"]
    if len(args) not in (1, 2):
        sys.exit(__doc__.strip().splitlines()[-1].strip())
    sys.stdout.write(mjcf(args[0], float(args[1]) if len(args) == 2 else 9.81,
                          Contacts() if "--contacts" in sys.argv else None))
