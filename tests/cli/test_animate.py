#!/usr/bin/env python3
"""biped7-cli animate: the page it writes, with the standard library only.

  test_animate.py page     --cli CLI --source DIR   the page is one self-contained file with the
                                                    gait in it; atomic output; the errors
  test_animate.py chromium --cli CLI --source DIR   headless Chromium loads it with no console
                                                    error and draws the robot: screenshots are
                                                    not blank and change with the slider
The chromium mode exits 77 (ctest: skipped) when no Chromium is installed.
"""
import argparse
import atexit
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SKIP = 77
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def gait_data(html):
    m = re.search(r"const BIPED7_GAIT = (\{.*?\});</script>", html, re.S)
    return json.loads(m.group(1)) if m else None


def page_checks(cli, src, work):
    csv = os.path.join(work, "level.csv")
    r = run([cli, "walk", "--quiet", "--output", csv])
    check(r.returncode == 0, f"walk: exit 0 (got {r.returncode}: {r.stderr.strip()})")
    html_path = os.path.join(work, "walk.html")
    r = run([cli, "animate", csv, "--output", html_path])
    check(r.returncode == 0 and r.stderr == "", f"animate: exit 0, quiet (got {r.returncode}: {r.stderr.strip()})")
    html = open(html_path, encoding="utf-8").read()
    # Self-contained: no external script, style, image or frame; three.js and the script inlined.
    check(not re.search(r"<(script|link|img|iframe)[^>]*\s(src|href)\s*=", html, re.I),
          "the page loads no external resource (no src= or href= on script, link, img, iframe)")
    check("Copyright 2010-2026 Three.js Authors" in html and "WebGLRenderer" in html,
          "three.js (with its licence notice) is inlined")
    check(html.count("</script>") == html.count("<script>"),
          "inlined code does not close its <script> element early")
    data = gait_data(html)
    check(data is not None, "the gait data is inlined as JSON")
    if data:
        t = data["t"]
        rows = open(csv).read().splitlines()
        header = rows[0].split(",")
        last_t = float(rows[-1].split(",")[0])
        check(abs(t[0]) < 1e-12 and abs(t[-1] - last_t) < 1e-5,
              f"frames span the walk: {t[0]} .. {t[-1]} s (CSV ends at {last_t} s)")
        steps = [b - a for a, b in zip(t, t[1:])]
        check(all(0.0099 < s < 0.0101 for s in steps[:-1]),
              f"decimated to 100 Hz (steps {min(steps):.4f} .. {max(steps):.4f} s)")
        check(len(data["phase"]) == len(t) and set(data["phase"]) <= {"s", "d"},
              "phase per frame")
        k = len(t) // 2
        row = rows[1 + round(t[k] / 0.001)].split(",")
        check(abs(float(row[header.index("base_x")]) - data["base_x"][k]) < 1e-5 and
              abs(float(row[header.index("q_left_knee")]) - data["q_left_knee"][k]) < 1e-5,
              "frame values are the CSV's at that time")
        check(data["model"]["legs"]["left"]["knee"] == [0, -0.3], "the robot geometry comes from the URDF")

    # Errors: exit status and one line naming the parameter, its value and what is valid.
    bad = os.path.join(work, "bad.csv")
    open(bad, "w").write("<robot/>\n")
    short = os.path.join(work, "short.csv")
    open(short, "w").write("\n".join(",".join(l.split(",")[:12]) for l in rows[:50]) + "\n")
    text = os.path.join(work, "text.csv")
    lines = list(rows[:5])
    fields = lines[3].split(",")
    fields[header.index("base_z")] = "high"
    lines[3] = ",".join(fields)
    open(text, "w").write("\n".join(lines) + "\n")
    target = os.path.join(work, "out.html")
    open(target, "w").write("keep me")
    cases = [
        ([os.path.join(work, "none.csv")], 3, "GAIT.csv = " + os.path.join(work, "none.csv") + ": cannot open the file for reading"),
        ([bad], 3, "GAIT.csv = " + bad + ": not a gait CSV: its header row must start with t,step,phase,support"),
        ([short], 3, "GAIT.csv = " + short + ": column q_left_hip is missing"),
        ([text], 3, "GAIT.csv = " + text + ": line 4, column base_z = 'high' is not a finite number"),
        ([csv, "--rate", "0"], 3, "--rate"),
        (["/dev/zero"], 3, "GAIT.csv = /dev/zero: line 1 is longer than a gait CSV row may be (64 KiB)"),
    ]
    for extra, status, message in cases:
        r = run([cli, "animate"] + extra + ["--output", target])
        err = r.stderr.strip().splitlines()
        check(r.returncode == status, f"animate {extra}: exit {status} (got {r.returncode})")
        check(len(err) == 1 and err[0].startswith("biped7-cli: error: ") and message in err[0],
              f"animate {extra}: one line containing '{message}' (got {r.stderr.strip()!r})")
    check(open(target).read() == "keep me", "a failed run leaves the existing output untouched")
    check(not [f for f in os.listdir(work) if f.startswith(".out.html")], "and no temporary file")
    r = run([cli, "animate", csv])
    check(r.returncode == 2 and "--output" in r.stderr, "--output is required (exit 2)")


# ----------------------------------------------------------------------------- chromium

def decode_png(path):
    """(width, height, rows of RGB(A) bytes): 8-bit, non-interlaced PNG, as Chromium writes."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace or color not in (2, 6):
                raise ValueError(f"unsupported PNG (depth {depth}, colour type {color})")
            bpp = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif f == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b, c = prev[i], prev[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, bpp, rows


def region_pixels(png, x0, y0, x1, y1):
    width, height, bpp, rows = png
    return [bytes(rows[y][x * bpp:x * bpp + 3]) for y in range(y0, min(y1, height)) for x in range(x0, min(x1, width), 2)]


def chromium_checks(cli, src, work, chromium):
    csv = os.path.join(work, "stairs.csv")
    r = run([cli, "walk", "--config", os.path.join(src, "scenarios", "stairs-up.yaml"), "--quiet", "--output", csv])
    check(r.returncode == 0, f"walk stairs-up: exit 0 (got {r.returncode}: {r.stderr.strip()})")
    html = os.path.join(work, "walk.html")
    r = run([cli, "animate", csv, "--output", html])
    check(r.returncode == 0, f"animate: exit 0 (got {r.returncode}: {r.stderr.strip()})")
    shots = []
    for i, t in enumerate(("1.0", "3.0")):
        shot = os.path.join(work, f"shot{i}.png")
        # --enable-unsafe-swiftshader: software WebGL for the 3D view on a machine without GPU
        # (without it Chromium warns that the automatic fallback is deprecated).
        cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
               "--enable-unsafe-swiftshader", f"--user-data-dir={os.path.join(work, f'profile{i}')}",
               "--window-size=1100,560", "--virtual-time-budget=3000", "--enable-logging=stderr", "--v=0",
               f"--screenshot={shot}", "--dump-dom", f"file://{html}#t={t}"]
        r = run(cmd, timeout=120)
        status = re.search(r'<output id="status"[^>]*>', r.stdout)
        attrs = dict(re.findall(r'data-(\w+)="([^"]*)"', status.group(0))) if status else {}
        check(attrs.get("ready") == "1", f"#t={t}: the page script ran to the end (status {attrs})")
        check(attrs.get("errors") == "0", f"#t={t}: no error, rejected promise or console.error in the page")
        check(attrs.get("webgl") == "1", f"#t={t}: the 3D view got a WebGL context")
        # Console messages of the browser itself (failed loads, deprecations), not only the page's.
        console = [l for l in r.stderr.splitlines() if ":CONSOLE" in l and "GL Driver Message" not in l]
        check(not console, f"#t={t}: no console message (got {console[:3]})")
        check(os.path.exists(shot), f"#t={t}: a screenshot was taken ({r.returncode}: {r.stderr[-300:]})")
        if os.path.exists(shot):
            shots.append((attrs.get("frame"), decode_png(shot)))
    if len(shots) == 2:
        check(shots[0][0] != shots[1][0], f"the two fragments show different frames ({shots[0][0]}, {shots[1][0]})")
        # The 2D view (left) and the 3D view (right), below the header.
        for name, box in (("2D view", (20, 90, 530, 500)), ("3D view", (570, 90, 1080, 500))):
            a, b = (region_pixels(s[1], *box) for s in shots)
            background = max(set(a), key=a.count)
            drawn = sum(p != background for p in a) / len(a)
            check(drawn > 0.03, f"{name}: the robot and terrain are drawn ({drawn:.1%} of pixels not background)")
            check(len(set(a)) > 20, f"{name}: more than a flat fill ({len(set(a))} colours)")
            changed = sum(p != q for p, q in zip(a, b)) / len(a)
            check(changed > 0.01, f"{name}: the picture changes between the two slider positions ({changed:.1%})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=("page", "chromium"))
    ap.add_argument("--cli", required=True)
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="biped7-animate-")
    atexit.register(shutil.rmtree, work, True)  # pass or fail: the suite counts what is left
    if args.mode == "page":
        page_checks(args.cli, args.source, work)
    else:
        chromium = next((shutil.which(c) for c in ("chromium", "chromium-browser") if shutil.which(c)), None)
        if not chromium:
            print("skipped: no chromium (apt-get install chromium)")
            return SKIP
        chromium_checks(args.cli, args.source, work, chromium)
    print(f"test_animate {args.mode}: {'all checks passed' if not failures else f'{len(failures)} checks failed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
