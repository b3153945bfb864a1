#!/bin/bash
# Installs the Debian 12 packages biped7 needs to build and test (idempotent: nothing is
# downloaded when they are all present). Works as root, or as a user with sudo.
#   tools/setup.sh                 the build and the tests
#   tools/setup.sh --with-figures  also matplotlib (biped7-cli plot) and Chromium (the test of
#                                  the animation page); without them those tests are skipped
#   tools/setup.sh --with-fuzzing  also Clang and its libFuzzer runtime (the sanitize preset)
#   tools/setup.sh --with-python   also Python's headers, venv and pip (the Python module: pip
#                                  install . builds it; its build needs nothing else from Debian)
# The options may be given together.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev liburdfdom-dev libyaml-cpp-dev libnlopt-cxx-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3
)
for option in "$@"; do
  case $option in
    --with-figures) packages+=(python3-matplotlib fonts-dejavu-core chromium) ;;
    --with-fuzzing) packages+=(clang-14 libclang-rt-14-dev) ;;
    --with-python) packages+=(python3-dev python3-venv python3-pip) ;;
    *) echo "setup: unknown option '$option': valid are --with-figures, --with-fuzzing and --with-python" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  as_root=()
elif command -v sudo >/dev/null; then
  as_root=(sudo)
else
  echo "setup: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
