#!/bin/bash
# Regenerates docs/figures/ (the README's pictures of the default walk): biped7-cli walk with
# the Table 1 defaults, biped7-cli plot, then each PNG reduced to a 64-colour palette (Pillow,
# a dependency of matplotlib) so that the committed pictures stay small.
# Usage: tools/plot/docs_figures.sh [BIPED7_CLI]   (default: build/release/biped7-cli)
set -euo pipefail
cd "$(dirname "$0")/../.."
cli=${1:-build/release/biped7-cli}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cli" walk --detail --quiet --output "$work/default.csv"
"$cli" plot "$work/default.csv" --output "$work/figures"
mkdir -p docs/figures
python=${BIPED7_PYTHON:-/usr/bin/python3}
"$python" - "$work/figures" docs/figures <<'PY'
import os, sys
from PIL import Image
source, target = sys.argv[1:]
for name in sorted(os.listdir(source)):
    if name.endswith(".png"):
        image = Image.open(os.path.join(source, name)).convert("RGB")
        image = image.quantize(colors=64, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
        tmp = os.path.join(target, "." + name + ".tmp")
        image.save(tmp, format="PNG", optimize=True)
        os.replace(tmp, os.path.join(target, name))
PY
ls -l docs/figures
