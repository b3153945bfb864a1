#!/usr/bin/env python3
"""biped7-cli plot: every panel for every scenario, image sizes, the reference image, errors.

Usage: test_plot.py --cli BIPED7_CLI --source SOURCE_DIR [--regenerate-reference]
Exit 77 (ctest: skipped) when no Python 3 here has matplotlib; the CLI picks its interpreter
the same way (BIPED7_PYTHON, python3, /usr/bin/python3).
"""
import argparse
import atexit
import concurrent.futures
import glob
import os
import struct
import subprocess
import sys
import shutil
import tempfile
import xml.etree.ElementTree as ET

SKIP = 77


def reexec_with_matplotlib():
    """Debian's python3-matplotlib is seen only by /usr/bin/python3, while ctest may run a
    python3 from elsewhere on the PATH: move to an interpreter that has it, or skip."""
    try:
        import matplotlib  # noqa: F401
        return
    except ImportError:
        pass
    for python in filter(None, (os.environ.get("BIPED7_PYTHON"), "/usr/bin/python3")):
        if os.path.realpath(python) == os.path.realpath(sys.executable) or not os.path.exists(python):
            continue
        if subprocess.run([python, "-c", "import matplotlib"], capture_output=True).returncode == 0:
            os.execv(python, [python] + sys.argv)
    print("skipped: no Python 3 with matplotlib (apt-get install python3-matplotlib)")
    sys.exit(SKIP)


PANELS = ["a_stick_diagram", "b_zmp", "c_com_velocity", "d_com_acceleration",
          "e_angular_velocity", "f_angular_acceleration", "g_inertial_force", "h_joint_torque"]
# Pixel sizes the tool promises (plot_gait.py: fixed figure sizes at 100 dpi).
SIZE_PANEL = (800, 500)
SIZE_STICK = {1: (1200, 450), 2: (1200, 700)}
# The share of pixels that differ by more than 0.1 (of full scale, in any channel) between a
# panel and its stored reference: edges antialiased a little differently by another matplotlib
# or FreeType build differ by less than that, and in few pixels; a robot drawn 5 cm higher
# moves about 0.6 % of them (the test checks that the metric sees it).
TOLERANCE = 0.001

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def svg_size(path):
    root = ET.parse(path).getroot()  # raises on a malformed file
    if root.tag != "{http://www.w3.org/2000/svg}svg":
        return None
    # matplotlib writes the size in points: 72 pt per inch, 100 px per inch.
    return tuple(round(float(root.get(k).rstrip("pt")) * 100 / 72) for k in ("width", "height"))


def check_panels(directory, gaits, what):
    for name in PANELS:
        expected = SIZE_STICK[gaits] if name.startswith("a_") else SIZE_PANEL
        png, svg = os.path.join(directory, name + ".png"), os.path.join(directory, name + ".svg")
        check(os.path.exists(png) and png_size(png) == expected,
              f"{what}: {name}.png is a PNG of {expected} px (got {png_size(png) if os.path.exists(png) else 'none'})")
        try:
            size = svg_size(svg) if os.path.exists(svg) else "none"
        except ET.ParseError as e:
            size = f"unparsable: {e}"
        check(size == expected, f"{what}: {name}.svg is an SVG of {expected} (got {size})")
    leftovers = [f for f in os.listdir(directory) if f.startswith(".")]
    check(not leftovers, f"{what}: no temporary files left (got {leftovers})")


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def changed_pixels(a_path, b_path):
    import matplotlib.image as mpimg
    a, b = mpimg.imread(a_path), mpimg.imread(b_path)
    if a.shape != b.shape:
        return float("inf")
    return float((abs(a[..., :3] - b[..., :3]).max(axis=2) > 0.1).mean())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--regenerate-reference", action="store_true")
    args = ap.parse_args()
    reexec_with_matplotlib()
    cli, src = args.cli, args.source
    data = os.path.join(src, "tests", "data", "figures")
    work = tempfile.mkdtemp(prefix="biped7-plot-")
    atexit.register(shutil.rmtree, work, True)  # pass or fail: the suite counts what is left

    # 1. Each scenario: walk --detail, then plot; every panel, both formats, the right size.
    scenarios = sorted(glob.glob(os.path.join(src, "scenarios", "*.yaml")))
    check(len(scenarios) > 0, "scenarios/ holds scenario files")

    def one(scenario):
        name = os.path.splitext(os.path.basename(scenario))[0]
        csv = os.path.join(work, name + ".csv")
        w = run([cli, "walk", "--config", scenario, "--detail", "--quiet", "--output", csv])
        if w.returncode != 0:
            return name, f"walk failed ({w.returncode}): {w.stderr.strip()}"
        p = run([cli, "plot", csv, "--output", os.path.join(work, name)])
        if p.returncode != 0:
            return name, f"plot failed ({p.returncode}): {p.stderr.strip()}"
        return name, None

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for name, error in pool.map(one, scenarios):
            check(error is None, f"scenario {name}: {error}")
            if error is None:
                check_panels(os.path.join(work, name), 1, f"scenario {name}")

    # 2. Two gaits overlaid (the chapter's nominal vs lowered hip): panel a gets a row each.
    nominal, low = os.path.join(work, "level.csv"), os.path.join(work, "level-low-hip.csv")
    if os.path.exists(nominal) and os.path.exists(low):
        r = run([cli, "plot", nominal, low, "--label", "nominal", "--label", "lowered hip",
                 "--output", os.path.join(work, "overlay")])
        check(r.returncode == 0, f"overlay: exit 0 (got {r.returncode}: {r.stderr.strip()})")
        check_panels(os.path.join(work, "overlay"), 2, "overlay")

    # 3. A rendered panel against its stored reference, from a stored CSV (so that changes to
    #    the walk itself do not move the reference): a and h (required columns only).
    ref_csv = os.path.join(data, "level-40ms.csv")
    out = os.path.join(work, "reference")
    r = run([cli, "plot", ref_csv, "--panels", "abh", "--output", out])
    check(r.returncode == 0, f"reference render: exit 0 (got {r.returncode}: {r.stderr.strip()})")
    check(sorted(os.listdir(out)) == sorted(f"{p}.{e}" for p in (PANELS[0], PANELS[1], PANELS[7])
                                            for e in ("png", "svg")),
          f"--panels abh writes exactly panels a, b and h (got {sorted(os.listdir(out))})")
    r2 = run([cli, "plot", ref_csv, "--panels", "a", "--output", out + "-again"])
    check(open(os.path.join(out, "a_stick_diagram.svg"), "rb").read()
          == open(os.path.join(out + "-again", "a_stick_diagram.svg"), "rb").read(),
          "rendering is deterministic: the same CSV gives the same SVG bytes")
    for name in ("a_stick_diagram", "h_joint_torque"):
        ref = os.path.join(data, f"reference_{name}.png")
        if args.regenerate_reference:
            shutil.copyfile(os.path.join(out, name + ".png"), ref)
        diff = changed_pixels(os.path.join(out, name + ".png"), ref)
        check(diff < TOLERANCE, f"{name}: share of pixels changed from the reference {diff:.5f} < {TOLERANCE}")
    # The metric notices a real change: the same walk with the robot 5 cm higher.
    lines = open(ref_csv).read().splitlines()
    header = lines[0].split(",")
    z = header.index("base_z")
    shifted = [lines[0]] + [",".join(f"{float(v) + 0.05:.6g}" if i == z else v
                                     for i, v in enumerate(l.split(","))) for l in lines[1:]]
    shifted_csv = os.path.join(work, "shifted.csv")
    open(shifted_csv, "w").write("\n".join(shifted) + "\n")
    run([cli, "plot", shifted_csv, "--panels", "a", "--output", out + "-shifted"])
    diff = changed_pixels(os.path.join(out + "-shifted", "a_stick_diagram.png"),
                               os.path.join(data, "reference_a_stick_diagram.png"))
    check(diff > 3 * TOLERANCE, f"a 5 cm higher robot differs from the reference: {diff:.5f} > {3 * TOLERANCE}")

    # 4. Errors: exit 3 and one line naming the parameter, its value and what is valid.
    bad = os.path.join(work, "bad.csv")
    open(bad, "w").write("<robot/>\n")
    short = os.path.join(work, "short.csv")
    open(short, "w").write("\n".join(",".join(l.split(",")[:40]) for l in lines) + "\n")
    nodetail = ref_csv
    # A nan where animate refuses one too, and an empty cell outside the cop_ columns.
    header_fields = lines[0].split(",")

    def with_cell(line_number, column, text):
        rows = [l.split(",") for l in lines]
        rows[line_number - 1][header_fields.index(column)] = text
        return "\n".join(",".join(r) for r in rows) + "\n"
    nan_csv, empty_csv = os.path.join(work, "nan.csv"), os.path.join(work, "empty.csv")
    open(nan_csv, "w").write(with_cell(3, "base_x", "nan"))
    open(empty_csv, "w").write(with_cell(4, "zmp_x", ""))
    # One byte past the 64 MiB that plot reads (a sparse file: no disk is used).
    huge_csv = os.path.join(work, "huge.csv")
    with open(huge_csv, "wb") as f:
        f.truncate((64 << 20) + 1)
    cases = [
        ([os.path.join(work, "none.csv")], 3, "GAIT.csv = " + os.path.join(work, "none.csv") + ": no such file"),
        ([bad], 3, "GAIT.csv = " + bad + ": not a gait CSV: its header row must start with t,step,phase,support"),
        ([short], 3, "GAIT.csv = " + short + ": column grf_left_x is missing"),
        ([nodetail, "--panels", "ac"], 3,
         "column left_thigh_com_vx is missing: panels c-g need the link columns that biped7-cli walk --detail writes"),
        ([nan_csv], 3, "GAIT.csv = " + nan_csv + ": line 3, column base_x = 'nan' is not a finite number"),
        ([empty_csv], 3, "GAIT.csv = " + empty_csv + ": line 4, column zmp_x is empty: only the cop_ columns may be"),
        ([huge_csv], 3, "GAIT.csv = " + huge_csv + " is larger than plot reads (64 MiB): plot a shorter walk"),
        (["/dev/zero"], 3, "GAIT.csv = /dev/zero is larger than plot reads (64 MiB)"),
        ([ref_csv, "--panels", "az"], 3, "--panels = az: valid panels are letters of abcdefgh"),
        ([ref_csv, ref_csv, ref_csv], 2, "gaits"),
    ]
    for extra, status, text in cases:
        target = os.path.join(work, "errors")
        r = run([cli, "plot"] + extra + ["--output", target])
        lines_err = r.stderr.strip().splitlines()
        check(r.returncode == status, f"plot {extra}: exit {status} (got {r.returncode})")
        check(len(lines_err) == 1 and lines_err[0].startswith("biped7-cli: error: ") and text in lines_err[0],
              f"plot {extra}: one line containing '{text}' (got {r.stderr.strip()!r})")
    # Without --detail and without --panels: the panels it can (a, b, h), status 0, and one
    # line saying which it left out.
    out_nd = os.path.join(work, "nodetail")
    r = run([cli, "plot", nodetail, "--output", out_nd])
    check(r.returncode == 0, f"plot of a CSV without --detail: exit 0 (got {r.returncode}: {r.stderr.strip()})")
    check(sorted(os.listdir(out_nd)) == sorted(f"{p}.{e}" for p in (PANELS[0], PANELS[1], PANELS[7])
                                               for e in ("png", "svg")) if os.path.isdir(out_nd) else False,
          "plot of a CSV without --detail draws exactly panels a, b and h")
    check(r.stderr.count("\n") == 1 and "has no --detail columns" in r.stderr and
          "left out panels c, d, e, f, g" in r.stderr,
          f"plot of a CSV without --detail says in one line which panels it left out (got {r.stderr.strip()!r})")
    file_target = os.path.join(work, "a-file")
    open(file_target, "w").write("x")
    r = run([cli, "plot", ref_csv, "--panels", "a", "--output", file_target])
    check(r.returncode == 3 and f"--output = {file_target}: exists and is not a directory" in r.stderr,
          f"--output naming a file: exit 3 and the message (got {r.returncode}: {r.stderr.strip()})")
    # No interpreter: the one-line message says what is missing and how to install it.
    r = run([cli, "plot", ref_csv, "--output", os.path.join(work, "x")],
            env=dict(os.environ, BIPED7_PYTHON="/nonexistent/python3"))
    check(r.returncode == 3 and r.stderr.count("\n") == 1 and
          "python3 = not found (tried /nonexistent/python3)" in r.stderr and
          "apt-get install python3-matplotlib" in r.stderr,
          f"no python3: exit 3 and how to install (got {r.returncode}: {r.stderr.strip()})")
    # An interpreter without matplotlib (python3 -S skips site-packages, as a bare Python would).
    wrapper = os.path.join(work, "bare-python")
    open(wrapper, "w").write(f"#!/bin/sh\nexec {sys.executable} -S -I \"$@\"\n")
    os.chmod(wrapper, 0o755)
    r = run([cli, "plot", ref_csv, "--output", os.path.join(work, "x")],
            env=dict(os.environ, BIPED7_PYTHON=wrapper))
    check(r.returncode == 3 and r.stderr.count("\n") == 1 and
          f"matplotlib = not installed for {wrapper}" in r.stderr,
          f"no matplotlib: exit 3 and the message (got {r.returncode}: {r.stderr.strip()})")

    total = len(failures)
    print(f"test_plot: {'all checks passed' if not total else f'{total} checks failed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
