#!/usr/bin/env bash
# Installs what the build needs and is missing: Debian packages (apt-get, as root) and
# the pinned Python venv. A second run finds everything and returns at once.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PKGS="build-essential check libsubunit-dev pkg-config libglib2.0-dev gcc-arm-none-eabi \
libnewlib-arm-none-eabi qemu-system-arm clang libclang-rt-14-dev llvm valgrind iproute2 \
util-linux procps lcov default-jdk-headless python3-venv"
# What a new machine is assumed to have before the first `make` (README): these and the
# packages of Debian's minimal base (Priority: required). tools/adcs_harness/dev/check_deps.py reads both.
BASE_PKGS="gcc make python3-venv git"

if [ "${1:-}" = "--list" ]; then echo $APT_PKGS; exit 0; fi
if [ "${1:-}" = "--base" ]; then echo $BASE_PKGS; exit 0; fi

missing=""
for p in $APT_PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
if [ -n "$missing" ]; then
    if [ "$(id -u)" = "0" ]; then
        echo "deps: installing Debian packages:$missing" >&2
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -q >&2
        # shellcheck disable=SC2086
        apt-get install -y -q --no-install-recommends $missing >&2
    else
        echo "deps: missing Debian packages. Run as root:" >&2
        echo "  sudo apt-get update && sudo apt-get install -y$missing" >&2
        exit 1
    fi
fi

# Debian's own python3 (3.11 on Debian 12), not whichever python3.11 is first on PATH
# (pyenv, a hand-built one): the venv must be what a new machine gets.
PY=${PYTHON:-/usr/bin/python3}
if ! "$PY" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null; then
    echo "deps: $PY is not Python 3.11 (set PYTHON=/path/to/python3.11)" >&2
    exit 1
fi
py_real=$(readlink -f "$(command -v "$PY")")
venv_base=$(sed -n 's/^executable = //p' .venv/pyvenv.cfg 2>/dev/null || true)
if [ ! -f .venv/.stamp ] || [ requirements.txt -nt .venv/.stamp ] \
        || [ "$(readlink -f "$venv_base" 2>/dev/null)" != "$py_real" ]; then
    echo "deps: creating .venv from requirements.txt with $PY" >&2
    rm -rf .venv
    "$PY" -m venv .venv
    .venv/bin/pip install -q --disable-pip-version-check -r requirements.txt >&2
    touch .venv/.stamp
fi
# The harness's own package (pyproject.toml: tools/adcs_harness), editable: the venv imports
# the working tree, so an edit needs no reinstall.  Built offline with the venv's setuptools.
if [ ! -f .venv/.stamp-pkg ] || [ pyproject.toml -nt .venv/.stamp-pkg ] || [ .venv/.stamp -nt .venv/.stamp-pkg ]; then
    echo "deps: installing the harness package (pyproject.toml) into .venv, editable" >&2
    .venv/bin/pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e . >&2
    touch .venv/.stamp-pkg
fi
