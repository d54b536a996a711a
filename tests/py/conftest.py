"""Shared pytest setup: the repository root and the build directory the tests use."""
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# Tests find built binaries here; `make BUILD=...` passes its build dir through ADCS_BUILD.
BUILD = Path(os.environ.get("ADCS_BUILD", ROOT / "build"))
for p in (ROOT, ROOT / "tools", ROOT / "hil"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))
