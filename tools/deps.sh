#!/usr/bin/env bash
# Installs what the build needs and is missing: Debian packages (apt-get, as root) and
# the pinned Python venv. A second run finds everything and returns at once.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PKGS="build-essential check libsubunit-dev pkg-config libglib2.0-dev gcc-arm-none-eabi \
libnewlib-arm-none-eabi qemu-system-arm clang llvm lld valgrind afl++ iproute2 util-linux \
python3-venv"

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

PY=${PYTHON:-}
if [ -z "$PY" ]; then
    for c in python3.11 python3; do
        if command -v "$c" >/dev/null 2>&1; then PY=$c; break; fi
    done
fi
if [ ! -f .venv/.stamp ] || [ requirements.txt -nt .venv/.stamp ]; then
    echo "deps: creating .venv from requirements.txt with $PY" >&2
    rm -rf .venv
    "$PY" -m venv .venv
    .venv/bin/pip install -q --disable-pip-version-check -r requirements.txt >&2
    touch .venv/.stamp
fi
