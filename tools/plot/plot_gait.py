#!/usr/bin/env python3
"""The chapter's figure panels (Figs. 1.8-1.15) from one gait CSV, or two overlaid.

Run by `biped7-cli plot` (apps/biped7-cli/cmd_plot.cpp), which chooses the interpreter and turns
this script's exit status into its own:
  0 done; 3 invalid input (one line on stderr: the parameter, its value, what is valid);
  5 a Python module is missing (its name on stderr; the CLI tries the next interpreter and then
  says how to install it). Anything else is a bug.

Panels, one SVG and one PNG each, in --output DIR:
  a_stick_diagram      stick figures every --stick-period s over the terrain under the feet
  b_zmp                ZMP x with the support polygon's bounds
  c_com_velocity       thigh and shank centre-of-mass velocity (x and z)
  d_com_acceleration   thigh and shank centre-of-mass acceleration (x and z)
  e_angular_velocity   thigh, shank and foot angular velocity
  f_angular_acceleration  thigh, shank and foot angular acceleration
  g_inertial_force     thigh and shank inertial force (x and z)
  h_joint_torque       ankle, hip and knee torques
c-g need the link columns of `biped7-cli walk --detail`; --panels chooses (e.g. abh).

The CSV carries no terrain, so panel a's ground is rebuilt from the feet: a stance foot in
single support, and both feet when standing at the start and the end, lie flat on the ground
(the chapter's gait, q_gs = q_gf = 0), so each gives a piece of the ground line; the pieces are
joined by their lines' intersection (slope transitions) or by a riser half-way between them
(stairs). The robot's geometry comes from the URDF.
"""
import argparse
import csv
import io
import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET

EXIT_INVALID = 3

# The most bytes of a gait CSV that plot reads: 64 MiB, about 8 times the default walk's CSV with
# --detail (8 MB, 4,500 samples). Its string table takes about 13 times the file's size in
# memory, so this bounds plot near 1 GB; a longer walk is plotted in pieces.
MAX_GAIT_BYTES = 64 << 20
EXIT_MISSING_MODULE = 5

DETAIL_FIELDS = ("com_vx", "com_vz", "com_ax", "com_az", "omega", "alpha",
                 "inertial_fx", "inertial_fz")

# Fixed pixel sizes (at DPI) so that tests can check them and reference images stay comparable.
DPI = 100
SIZE_STICK_ONE = (12.0, 4.5)   # 1200 x 450 px
SIZE_STICK_TWO = (12.0, 7.0)   # 1200 x 700 px: one row per gait
SIZE_PANEL = (8.0, 5.0)        # 800 x 500 px


class InvalidInput(Exception):
    """A one-line message naming the parameter, its value and what is valid."""


def required_columns():
    cols = ["t", "step", "phase", "support", "base_x", "base_z", "base_pitch",
            "base_xd", "base_zd", "base_pitchd", "base_xdd", "base_zdd", "base_pitchdd"]
    for side in ("left", "right"):
        for j in ("hip", "knee", "ankle"):
            cols += [f"q_{side}_{j}", f"qd_{side}_{j}", f"qdd_{side}_{j}", f"tau_{side}_{j}"]
    cols += ["zmp_x", "zmp_z", "zmp_margin"]
    for foot in ("left", "right"):
        cols += [f"grf_{foot}_x", f"grf_{foot}_z", f"cop_{foot}_x"]
    return cols


# ----------------------------------------------------------------------------- reading

def read_gait(path, np):
    """Columns of a gait CSV as numpy arrays (strings for phase and support, NaN for empty)."""
    try:
        # A bounded read: a file, a pipe or a device that never ends costs at most the limit.
        with open(path, "rb") as f:
            raw = f.read(MAX_GAIT_BYTES + 1)
        if len(raw) > MAX_GAIT_BYTES:
            raise InvalidInput(f"GAIT.csv = {path} is larger than plot reads ({MAX_GAIT_BYTES >> 20} MiB): "
                               "plot a shorter walk, or a part of this one")
        reader = csv.reader(io.StringIO(raw.decode("utf-8"), newline=""))
        header = next(reader, None)
        rows = list(reader)
    except FileNotFoundError:
        raise InvalidInput(f"GAIT.csv = {path}: no such file")
    except (UnicodeDecodeError, csv.Error) as e:
        raise InvalidInput(f"GAIT.csv = {path}: not a gait CSV ({e}): expected the CSV that "
                           "biped7-cli walk writes")
    except OSError as e:
        raise InvalidInput(f"GAIT.csv = {path}: cannot read: {e.strerror}")
    if not header or header[0].strip() != "t":
        raise InvalidInput(f"GAIT.csv = {path}: not a gait CSV: its header row must start with "
                           "t,step,phase,support (docs/conventions.md, the CSV of biped7-cli walk)")
    header = [h.strip() for h in header]
    index = {name: i for i, name in enumerate(header)}
    for name in required_columns():
        if name not in index:
            raise InvalidInput(f"GAIT.csv = {path}: column {name} is missing: a gait CSV has "
                               "the required columns of docs/conventions.md (biped7-cli walk)")
    if len(rows) < 2:
        raise InvalidInput(f"GAIT.csv = {path}: {len(rows)} sample rows: at least 2 are needed")
    for k, r in enumerate(rows):
        if len(r) != len(header):
            raise InvalidInput(f"GAIT.csv = {path}: line {k + 2} has {len(r)} fields: the "
                               f"header has {len(header)}")
    # One string table converted column by column in numpy: a 10 MB walk in a fraction of a
    # second, where a Python loop over the cells takes seconds.
    table = np.array(rows, dtype=str)
    data = {}
    for name, i in index.items():
        column = table[:, i]
        if name in ("phase", "support"):
            data[name] = column
            continue
        # Only a foot's centre of pressure may be empty (the foot carries nothing); every other
        # cell is a finite number, as animate checks too.
        empty = column == ""
        if empty.any() and not name.startswith("cop_"):
            k = int(np.argmax(empty))
            raise InvalidInput(f"GAIT.csv = {path}: line {k + 2}, column {name} is empty: "
                               "only the cop_ columns may be")
        column = np.where(empty, "nan", column)
        try:
            data[name] = column.astype(float)
        except ValueError:
            for k, cell in enumerate(column):
                try:
                    float(cell)
                except ValueError:
                    raise InvalidInput(f"GAIT.csv = {path}: line {k + 2}, column {name} = "
                                       f"'{cell}' is not a number")
        bad = ~np.isfinite(data[name]) & ~empty
        if bad.any():
            k = int(np.argmax(bad))
            raise InvalidInput(f"GAIT.csv = {path}: line {k + 2}, column {name} = "
                               f"'{column[k]}' is not a finite number")
    if not np.all(np.diff(data["t"]) > 0):
        k = int(np.argmax(~(np.diff(data["t"]) > 0)))
        raise InvalidInput(f"GAIT.csv = {path}: t = {data['t'][k + 1]:g} s on line {k + 3} does "
                           "not increase: time must be strictly increasing")
    for name in ("phase", "support"):
        allowed = ("double", "single") if name == "phase" else ("left", "right")
        bad = [v for v in data[name] if v not in allowed]
        if bad:
            raise InvalidInput(f"GAIT.csv = {path}: column {name} = '{bad[0]}': valid values "
                               f"are {' and '.join(allowed)}")
    return data


def missing_detail(data, leg):
    """The first link column of `walk --detail` that `data` lacks, or None."""
    for link in ("thigh", "shank", "foot"):
        for field in DETAIL_FIELDS:
            name = f"{leg}_{link}_{field}"
            if name not in data:
                return name
    return None


def read_geometry(path):
    """Joint origins (x, z) from the URDF, per side, and the torso length (drawing only)."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise InvalidInput(f"--urdf = {path}: not a readable URDF: {e}")
    origins = {}
    for joint in root.iter("joint"):
        origin = joint.find("origin")
        xyz = [0.0, 0.0, 0.0]
        if origin is not None and origin.get("xyz"):
            xyz = [float(v) for v in origin.get("xyz").split()]
        origins[joint.get("name")] = (xyz[0], xyz[2])
    geo = {"torso_length": 0.3}
    for link in root.iter("link"):
        if link.get("name") == "torso":
            cyl = link.find("visual/geometry/cylinder")
            org = link.find("visual/origin")
            if cyl is not None:
                z0 = float(org.get("xyz").split()[2]) if org is not None and org.get("xyz") else 0
                geo["torso_length"] = z0 + float(cyl.get("length")) / 2
    for side in ("left", "right"):
        for name in ("hip", "knee", "ankle", "heel_joint", "toe_joint", "sole_joint"):
            joint = f"{side}_{name}"
            if joint not in origins:
                raise InvalidInput(f"--urdf = {path}: joint {joint} is missing: the robot needs "
                                   "the joints and contact frames of docs/conventions.md")
            geo[f"{side}_{name.replace('_joint', '')}"] = origins[joint]
    return geo


# ----------------------------------------------------------------------------- kinematics

def rotate(theta, p, np):
    """A pitch theta about +y maps local (x, z) to (x cos + z sin, -x sin + z cos)."""
    c, s = np.cos(theta), np.sin(theta)
    return p[0] * c + p[1] * s, -p[0] * s + p[1] * c


def forward_kinematics(d, geo, np):
    """World (x, z) arrays of every drawn point: hip, torso top, and per side knee, ankle,
    heel, toe."""
    pitch = d["base_pitch"]
    base = (d["base_x"], d["base_z"])
    pts = {}
    tx, tz = rotate(pitch, (0.0, geo["torso_length"]), np)
    pts["torso_top"] = (base[0] + tx, base[1] + tz)
    for side in ("left", "right"):
        hx, hz = rotate(pitch, geo[f"{side}_hip"], np)
        hip = (base[0] + hx, base[1] + hz)
        thigh = pitch + d[f"q_{side}_hip"]
        kx, kz = rotate(thigh, geo[f"{side}_knee"], np)
        knee = (hip[0] + kx, hip[1] + kz)
        shank = thigh + d[f"q_{side}_knee"]
        ax, az = rotate(shank, geo[f"{side}_ankle"], np)
        ankle = (knee[0] + ax, knee[1] + az)
        foot = shank + d[f"q_{side}_ankle"]
        pts[f"{side}_hip"], pts[f"{side}_knee"], pts[f"{side}_ankle"] = hip, knee, ankle
        for c in ("heel", "toe", "sole"):
            cx, cz = rotate(foot, geo[f"{side}_{c}"], np)
            pts[f"{side}_{c}"] = (ankle[0] + cx, ankle[1] + cz)
    return pts


def flat_feet(d, pts, np):
    """(heel, toe) pairs of feet known to be flat on the ground: both feet at the first and the
    last sample (a walk starts and ends standing), the stance foot in the middle of every
    single-support interval."""
    n = len(d["t"])
    pairs = []

    def add(side, k):
        h, t = pts[f"{side}_heel"], pts[f"{side}_toe"]
        pairs.append(((float(h[0][k]), float(h[1][k])), (float(t[0][k]), float(t[1][k]))))

    for k in (0, n - 1):
        add("left", k)
        add("right", k)
    single = d["phase"] == "single"
    k = 0
    while k < n:
        if not single[k]:
            k += 1
            continue
        start = k
        while k < n and single[k] and d["support"][k] == d["support"][start] \
                and d["step"][k] == d["step"][start]:
            k += 1
        add(str(d["support"][start]), (start + k - 1) // 2)
    pairs.sort(key=lambda p: p[0][0])
    unique = []
    for p in pairs:
        if unique and abs(p[0][0] - unique[-1][0][0]) < 0.01 and abs(p[0][1] - unique[-1][0][1]) < 0.01:
            continue
        unique.append(p)
    return unique


def terrain_polyline(pairs, margin=0.3):
    """The ground line through the flat feet, extended by `margin` m at both ends."""
    def direction(a, b):
        L = math.hypot(b[0] - a[0], b[1] - a[1])
        return ((b[0] - a[0]) / L, (b[1] - a[1]) / L)

    first, last = pairs[0], pairs[-1]
    u0, u1 = direction(*first), direction(*last)
    line = [(first[0][0] - margin * u0[0], first[0][1] - margin * u0[1]), first[0]]
    for A, B in zip(pairs, pairs[1:]):
        a1, b0 = A[1], B[0]
        ua, ub = direction(*A), direction(*B)
        cross = ua[0] * ub[1] - ua[1] * ub[0]
        line.append(a1)
        if b0[0] <= a1[0]:          # overlapping feet: keep the line going
            pass
        elif abs(cross) < 1e-3:     # parallel pieces
            offset = ua[0] * (b0[1] - a1[1]) - ua[1] * (b0[0] - a1[0])
            if abs(offset) > 0.002 and abs(ua[1]) < 1e-3:   # level treads at two heights: a riser
                m = 0.5 * (a1[0] + b0[0])
                line += [(m, a1[1]), (m, b0[1])]
        else:                       # a change of slope: where the two ground lines meet
            s = ((b0[0] - a1[0]) * ub[1] - (b0[1] - a1[1]) * ub[0]) / cross
            p = (a1[0] + s * ua[0], a1[1] + s * ua[1])
            if a1[0] < p[0] < b0[0]:
                line.append(p)
        line.append(b0)
    line += [last[1], (last[1][0] + margin * u1[0], last[1][1] + margin * u1[1])]
    return line


def support_bounds(d, pts, line, np, tolerance=0.005):
    """Lowest and highest world x of the support polygon at every sample: the heel and toe
    points, of the feet carrying load, that touch the rebuilt ground (within `tolerance` m);
    a loaded foot touching with neither (a numerical corner case) counts its lower point."""
    lx = np.array([p[0] for p in line])
    lz = np.array([p[1] for p in line])
    n = len(d["t"])
    lo = np.full(n, np.inf)
    hi = np.full(n, -np.inf)
    for side in ("left", "right"):
        loaded = d[f"grf_{side}_z"] > 1.0
        hx, hz = pts[f"{side}_heel"]
        tx, tz = pts[f"{side}_toe"]
        heel_on = np.abs(hz - np.interp(hx, lx, lz)) < tolerance
        toe_on = np.abs(tz - np.interp(tx, lx, lz)) < tolerance
        neither = ~heel_on & ~toe_on
        heel_on |= neither & (hz <= tz)
        toe_on |= neither & (tz < hz)
        for on, x in ((heel_on, hx), (toe_on, tx)):
            use = loaded & on
            lo = np.where(use, np.minimum(lo, x), lo)
            hi = np.where(use, np.maximum(hi, x), hi)
    lo[~np.isfinite(lo)] = np.nan
    hi[~np.isfinite(hi)] = np.nan
    return lo, hi


# ----------------------------------------------------------------------------- drawing

def setup_matplotlib():
    try:
        import numpy as np
        import matplotlib
    except ImportError as e:
        print(e.name or "matplotlib", file=sys.stderr)
        sys.exit(EXIT_MISSING_MODULE)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # Deterministic output: the same CSV gives the same bytes (SVG ids, fonts, no dates).
    matplotlib.rcParams.update({
        "svg.hashsalt": "biped7",
        "svg.fonttype": "path",
        "font.family": "DejaVu Sans",
        "font.size": 9,
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "path.simplify": True,
    })
    return np, matplotlib, plt


def save(fig, directory, name):
    """Writes name.svg and name.png atomically (temporary file, then rename)."""
    umask = os.umask(0)
    os.umask(umask)
    written = []
    for ext, metadata in (("svg", {"Date": None, "Creator": "biped7-cli plot"}),
                          ("png", {"Software": None})):
        target = os.path.join(directory, f"{name}.{ext}")
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=f".{ext}.tmp", dir=directory)
        try:
            with os.fdopen(fd, "wb") as f:
                fig.savefig(f, format=ext, metadata=metadata)
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 would surprise: files get the usual mode
            os.replace(tmp, target)
        except BaseException:
            os.unlink(tmp)
            raise
        written.append(target)
    return written


STYLES = ("-", "--")


def label(base, gait, gaits):
    return base if len(gaits) == 1 else f"{base} ({gait['label']})"


def panel_stick(gaits, plt, np, period):
    fig, axes = plt.subplots(len(gaits), 1, squeeze=False,
                             figsize=SIZE_STICK_ONE if len(gaits) == 1 else SIZE_STICK_TWO)
    for ax, g in zip(axes[:, 0], gaits):
        d, pts, line = g["data"], g["points"], g["terrain"]
        lx = [p[0] for p in line]
        lz = [p[1] for p in line]
        floor = min(lz) - 0.15
        ax.fill_between(lx, lz, floor, color="0.85", linewidth=0, label="terrain (from the stance feet)")
        ax.plot(lx, lz, color="0.35", linewidth=1.0)
        t = d["t"]
        times = np.arange(t[0], t[-1] + 1e-9, period)
        frames = np.unique(np.searchsorted(t, times).clip(0, len(t) - 1))
        colors = {"left": "tab:blue", "right": "tab:red"}
        for k in frames:
            ax.plot([pts["left_hip"][0][k], pts["torso_top"][0][k]],
                    [pts["left_hip"][1][k], pts["torso_top"][1][k]], color="0.2", linewidth=1.0)
            for side in ("left", "right"):
                chain = [f"{side}_{p}" for p in ("hip", "knee", "ankle", "heel", "toe", "ankle")]
                ax.plot([pts[c][0][k] for c in chain], [pts[c][1][k] for c in chain],
                        color=colors[side], linewidth=0.8, alpha=0.8)
        ax.plot(d["zmp_x"], d["zmp_z"], ".", color="tab:green", markersize=1.5)
        ax.plot([], [], color="0.2", label="torso")
        ax.plot([], [], color=colors["left"], label="left leg")
        ax.plot([], [], color=colors["right"], label="right leg")
        ax.plot([], [], ".", color="tab:green", label="ZMP")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_ylim(floor, max(np.max(pts["torso_top"][1]), max(lz)) + 0.1)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
        title = f"(a) stick diagram, every {period:g} s"
        ax.set_title(title if len(gaits) == 1 else f"{title}: {g['label']}")
        ax.legend(loc="upper left", fontsize=7, ncol=5)
    fig.tight_layout()
    return fig


def panel_zmp(gaits, plt, np):
    fig, ax = plt.subplots(figsize=SIZE_PANEL)
    for i, g in enumerate(gaits):
        d = g["data"]
        color = "k" if len(gaits) == 1 else f"C{i}"
        ax.plot(d["t"], g["bounds"][0], STYLES[i], color="tab:red", linewidth=0.9,
                label=label("support polygon, rear bound", g, gaits))
        ax.plot(d["t"], g["bounds"][1], STYLES[i], color="tab:blue", linewidth=0.9,
                label=label("support polygon, front bound", g, gaits))
        ax.plot(d["t"], d["zmp_x"], STYLES[i], color=color, linewidth=1.4, label=label("ZMP x", g, gaits))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("x [m]")
    ax.set_title("(b) ZMP and the support polygon's bounds (world x)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def panel_lines(gaits, plt, title, rows, leg):
    """rows: list of (y label, [(legend, column template with {leg})])."""
    fig, axes = plt.subplots(len(rows), 1, squeeze=False, sharex=True, figsize=SIZE_PANEL)
    for ax, (ylabel, series) in zip(axes[:, 0], rows):
        for i, g in enumerate(gaits):
            for j, (name, column) in enumerate(series):
                ax.plot(g["data"]["t"], g["data"][column.format(leg=leg)], STYLES[i],
                        color=f"C{j}", linewidth=1.0, label=label(name, g, gaits))
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].set_title(title)
    fig.tight_layout()
    return fig


PANELS = "abcdefgh"
DETAIL_PANELS = "cdefg"


def render(gaits, directory, leg, period, panels):
    np, matplotlib, plt = setup_matplotlib()
    links2 = [("thigh", "{leg}_thigh_"), ("shank", "{leg}_shank_")]
    links3 = links2 + [("foot", "{leg}_foot_")]

    def series(links, field):
        return [(n, c + field) for n, c in links]

    figures = [
        ("a_stick_diagram", lambda: panel_stick(gaits, plt, np, period)),
        ("b_zmp", lambda: panel_zmp(gaits, plt, np)),
        ("c_com_velocity", lambda: panel_lines(gaits, plt, f"(c) centre-of-mass velocity, {leg} leg", [
            ("v_x [m/s]", series(links2, "com_vx")), ("v_z [m/s]", series(links2, "com_vz"))], leg)),
        ("d_com_acceleration", lambda: panel_lines(gaits, plt, f"(d) centre-of-mass acceleration, {leg} leg", [
            ("a_x [m/s²]", series(links2, "com_ax")), ("a_z [m/s²]", series(links2, "com_az"))], leg)),
        ("e_angular_velocity", lambda: panel_lines(gaits, plt, f"(e) angular velocity, {leg} leg", [
            ("ω [rad/s]", series(links3, "omega"))], leg)),
        ("f_angular_acceleration", lambda: panel_lines(gaits, plt, f"(f) angular acceleration, {leg} leg", [
            ("α [rad/s²]", series(links3, "alpha"))], leg)),
        ("g_inertial_force", lambda: panel_lines(gaits, plt, f"(g) inertial force −m a, {leg} leg", [
            ("F_x [N]", series(links2, "inertial_fx")), ("F_z [N]", series(links2, "inertial_fz"))], leg)),
        ("h_joint_torque", lambda: panel_lines(gaits, plt, f"(h) joint torques, {leg} leg", [
            ("τ [N·m]", [("ankle", "tau_{leg}_ankle"), ("hip", "tau_{leg}_hip"), ("knee", "tau_{leg}_knee")])], leg)),
    ]
    written = []
    for name, make in figures:
        if name[0] not in panels:
            continue
        fig = make()
        written += save(fig, directory, name)
        plt.close(fig)
    return written


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("csv", nargs="+", help="one gait CSV, or two to overlay")
    parser.add_argument("--output", required=True, help="directory for the panel files")
    parser.add_argument("--urdf", required=True, help="the robot the gaits were planned for")
    parser.add_argument("--label", action="append", default=[], help="legend name of each CSV")
    parser.add_argument("--leg", choices=("left", "right"), default="left")
    parser.add_argument("--stick-period", type=float, default=0.2)
    parser.add_argument("--panels", default=None,
                        help="which of the panels a-h to draw (default: all the CSVs have columns for)")
    args = parser.parse_args(argv)
    if len(args.csv) > 2:
        raise InvalidInput(f"GAIT.csv: {len(args.csv)} files given: plot takes one, or two to overlay")
    if not (args.stick_period > 0):
        raise InvalidInput(f"--stick-period = {args.stick_period:g} s: must be > 0")
    if args.panels is not None and (not args.panels or any(p not in PANELS for p in args.panels)):
        raise InvalidInput(f"--panels = {args.panels}: valid panels are letters of {PANELS}")
    np, _, _ = setup_matplotlib()
    geo = read_geometry(args.urdf)
    gaits = []
    for i, path in enumerate(args.csv):
        d = read_gait(path, np)
        missing = missing_detail(d, args.leg)
        if missing and args.panels is None:
            # Asked for nothing in particular: draw what this CSV has the columns for.
            print(f"plot: GAIT.csv = {path} has no --detail columns (no {missing}): left out panels "
                  f"{', '.join(DETAIL_PANELS)}, which need the link columns of biped7-cli walk --detail",
                  file=sys.stderr)
            args.panels = "".join(p for p in PANELS if p not in DETAIL_PANELS)
        elif missing and any(p in DETAIL_PANELS for p in args.panels):
            raise InvalidInput(f"GAIT.csv = {path}: column {missing} is missing: panels c-g "
                               "need the link columns that biped7-cli walk --detail writes")
        pts = forward_kinematics(d, geo, np)
        line = terrain_polyline(flat_feet(d, pts, np))
        name = args.label[i] if i < len(args.label) else os.path.splitext(os.path.basename(path))[0]
        gaits.append({"data": d, "points": pts, "terrain": line, "label": name,
                      "bounds": support_bounds(d, pts, line, np)})
    if args.panels is None:
        args.panels = PANELS
    if os.path.exists(args.output) and not os.path.isdir(args.output):
        raise InvalidInput(f"--output = {args.output}: exists and is not a directory")
    try:
        os.makedirs(args.output, exist_ok=True)
    except OSError as e:
        raise InvalidInput(f"--output = {args.output}: cannot create the directory: {e.strerror}")
    render(gaits, args.output, args.leg, args.stick_period, args.panels)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except InvalidInput as e:
        print(e, file=sys.stderr)
        sys.exit(EXIT_INVALID)
