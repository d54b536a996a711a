"""tools/adcs_harness/dev/check_deps.py: the check that a hand-installed package cannot fool.  make test runs
the check itself on the real tree (extra deps_check); these tests show that it fails, naming
the file and the package, when tools/deps.sh's list lacks what the build uses."""
import shutil
import subprocess
import sys

import pytest
from conftest import ROOT

CHECK = ROOT / "tools" / "adcs_harness" / "dev" / "check_deps.py"

pytestmark = pytest.mark.skipif(shutil.which("dpkg-query") is None,
                                reason="not a Debian machine (no dpkg-query)")


def listed():
    r = subprocess.run(["bash", str(ROOT / "tools" / "deps.sh"), "--list"], capture_output=True,
                       text=True, check=True)
    return r.stdout.split()


def check(tmp_path, *args):
    return subprocess.run([sys.executable, str(CHECK), "--build", str(tmp_path / "nobuild"),
                           *map(str, args)], capture_output=True, text=True, timeout=300)


def test_leaving_out_the_sanitizer_runtime_package_fails_naming_both(tmp_path):
    pkgs = listed()
    assert "libclang-rt-14-dev" in pkgs
    r = check(tmp_path, "--packages", " ".join(p for p in pkgs if p != "libclang-rt-14-dev"),
              "--programs", "")
    assert r.returncode == 1, r.stdout + r.stderr
    bad = [ln for ln in r.stdout.splitlines() if "libclang_rt.asan-x86_64.a" in ln]
    assert bad and "libclang-rt-14-dev" in bad[0], r.stdout
    assert "Traceback" not in r.stderr


def test_leaving_out_qemu_fails_for_the_program(tmp_path):
    pkgs = [p for p in listed() if p != "qemu-system-arm"]
    r = check(tmp_path, "--packages", " ".join(pkgs), "--programs", "qemu-system-arm")
    assert r.returncode == 1
    assert any("qemu-system-arm" in ln and "neither lists nor pulls in" in ln
               for ln in r.stdout.splitlines()), r.stdout


def test_a_program_no_package_owns_is_reported(tmp_path):
    tool = tmp_path / "handmade-tool"
    tool.write_text("#!/bin/sh\n")
    tool.chmod(0o755)
    r = check(tmp_path, "--programs", f"{tool} no-such-program-anywhere")
    assert r.returncode == 1
    assert f"{tool} belongs to no Debian package" in r.stdout
    assert "program no-such-program-anywhere: not found" in r.stdout


def test_help_and_bad_option():
    r = subprocess.run([sys.executable, str(CHECK), "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "--packages" in r.stdout
    r = subprocess.run([sys.executable, str(CHECK), "--bogus"], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr
