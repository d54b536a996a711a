#!/usr/bin/env python3
"""Check that every external program and library the build and the tests use comes from a
Debian package that tools/deps.sh installs (or pulls in), or from the machine's assumed base.

A package installed by hand on the developer's machine hides a missing install step: the
build works here and fails on a new machine.  This check resolves each program, runtime,
header and shared library to the file that is really used, asks dpkg which package owns it,
and fails, naming both, when that package is neither in the closure of deps.sh's list
(`apt-cache depends --recurse`) nor in the base (deps.sh --base, and Debian's Priority:
required packages, which a minimal root has).  The Python side must be exactly the pinned
requirements.txt in a venv made from Debian's python3.

Exit status 0 when everything is accounted for, 1 when something is not, 2 when the check
cannot run (no dpkg: not a Debian machine).
"""
import argparse
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def run(cmd, **kw):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=120, **kw)
    except (OSError, subprocess.TimeoutExpired) as e:
        return subprocess.CompletedProcess(cmd, 127, "", str(e))


def deps_sh(flag):
    r = run(["bash", str(ROOT / "tools" / "deps.sh"), flag])
    if r.returncode != 0:
        raise SystemExit(f"check_deps: tools/deps.sh {flag} failed: {r.stderr.strip()}")
    return r.stdout.split()


def closure(pkgs):
    """Every package `apt-get install --no-install-recommends pkgs` installs (and more: all
    alternatives of an or-dependency are followed, which only makes the check lenient on
    which alternative is used, never on a package missing from the list)."""
    r = run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
             "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances", *pkgs])
    if r.returncode != 0:
        raise SystemExit(f"check_deps: apt-cache depends failed: {r.stderr.strip()}")
    return {ln.split(":")[0].strip("<>") for ln in r.stdout.splitlines() if not ln.startswith(" ")}


def required_priority():
    r = run(["dpkg-query", "-W", "-f=${Package} ${Priority} ${Essential}\n"])
    return {ln.split()[0] for ln in r.stdout.splitlines()
            if len(ln.split()) >= 2 and (ln.split()[1] == "required" or ln.endswith(" yes"))}


def owner(path):
    """The Debian package owning path, trying the merged-/usr twin (/bin <-> /usr/bin)."""
    cands = [str(path)]
    p = str(path)
    for a, b in (("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/"), ("/usr/lib/", "/lib/")):
        if p.startswith(a):
            cands.append(b + p[len(a):])
        elif p.startswith(b):
            cands.append(a + p[len(b):])
    for c in cands:
        r = run(["dpkg-query", "-S", c])
        if r.returncode == 0:
            # "pkg1, pkg2: /path" (diversions print extra lines; take the owner line)
            for ln in r.stdout.splitlines():
                if ln.endswith(": " + c) and not ln.startswith("diversion"):
                    return [x.strip().split(":")[0] for x in ln[: -len(c) - 2].split(",")]
    return None


class Checker:
    def __init__(self, allowed, venv):
        self.allowed = allowed
        self.venv = Path(venv).resolve()
        self.rows = []       # (what, path, package or None, ok)
        self.problems = []

    def file(self, what, path):
        if path is None:
            self.problems.append(f"{what}: not found (is its package in tools/deps.sh?)")
            self.rows.append((what, "-", "-", False))
            return
        real = Path(os.path.realpath(path))
        if self.venv in real.parents:
            self.rows.append((what, str(real), "(venv: requirements.txt)", True))
            return
        pkgs = owner(real) or owner(path)
        if pkgs is None:
            self.problems.append(f"{what}: {real} belongs to no Debian package "
                                 "(installed by hand? tools/deps.sh cannot reproduce it)")
            self.rows.append((what, str(real), "-", False))
            return
        ok = any(p in self.allowed for p in pkgs)
        if not ok:
            self.problems.append(f"{what}: {real} is from Debian package {', '.join(pkgs)}, "
                                 "which tools/deps.sh neither lists nor pulls in")
        self.rows.append((what, str(real), ", ".join(pkgs), ok))

    def program(self, name):
        self.file(f"program {name}", shutil.which(name))


def compiler_file(cc, flags, name, kind="file"):
    """Where the compiler driver finds a file or program it would use (None if it does not)."""
    opt = "-print-prog-name=" if kind == "prog" else "-print-file-name="
    r = run([cc, *flags, opt + name])
    p = r.stdout.strip()
    if r.returncode != 0 or not p or p == name or not os.path.isabs(p):
        p = shutil.which(p) if p and kind == "prog" else None
    return p if p and os.path.exists(p) else None


def headers(cc, cflags, names):
    """The header files cc really reads for #include <name> (system headers included)."""
    src = "".join(f"#include <{n}>\n" for n in names)
    r = run([cc, *cflags, "-M", "-x", "c", "-"], input=src)
    if r.returncode != 0:
        return {n: None for n in names}
    deps = r.stdout.replace("\\\n", " ").split(":", 1)[-1].split()
    return {n: next((d for d in deps if d.endswith("/" + n)), None) for n in names}


def elf_files(build):
    for variant in ("host", "asan"):
        for p in sorted((Path(build) / variant).rglob("*")) if (Path(build) / variant).is_dir() else []:
            if p.is_file() and os.access(p, os.X_OK) and p.suffix not in (".sh", ".py"):
                with open(p, "rb") as f:
                    if f.read(4) == b"\x7fELF":
                        yield p


def shared_libs(exe, cache):
    r = run(["ldd", str(exe)])
    for ln in r.stdout.splitlines():
        m = re.search(r"=>\s+(/\S+)", ln) or re.match(r"\s*(/\S+)\s+\(", ln)
        if m and m.group(1) not in cache:
            cache.add(m.group(1))
            yield m.group(1)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--packages", help="the Debian packages to check against "
                    "(default: tools/deps.sh --list); to show the check failing, leave one out")
    ap.add_argument("--programs", default="", help="external programs the build and tests run")
    ap.add_argument("--cc", default="gcc", help="host C compiler (runtimes: libasan, libubsan)")
    ap.add_argument("--fuzz-cc", default="clang", help="fuzzer compiler (libFuzzer, sanitizers)")
    ap.add_argument("--arm-cc", default="arm-none-eabi-gcc", help="cross compiler")
    ap.add_argument("--arm-flags", default="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard "
                    "-mfpu=fpv4-sp-d16", help="target flags for the cross runtime libraries")
    ap.add_argument("--pkg-config", default="check glib-2.0", help="pkg-config modules used")
    ap.add_argument("--build", default="build", help="build directory (its ELF files' "
                    "shared libraries are checked too)")
    ap.add_argument("--venv", default=str(ROOT / ".venv"), help="the project's venv")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every resolved file")
    args = ap.parse_args(argv)

    if shutil.which("dpkg-query") is None or shutil.which("apt-cache") is None:
        print("check_deps: no dpkg/apt-cache here (not Debian): nothing to check against",
              file=sys.stderr)
        return 2
    listed = args.packages.split() if args.packages is not None else deps_sh("--list")
    base = deps_sh("--base")
    allowed = closure(listed + base) | required_priority() | {"apt"}
    ck = Checker(allowed, args.venv)

    for prog in args.programs.split():
        ck.program(prog)
    cc = args.cc
    for prog in ("cc1", "collect2", "ld", "as", "lto-wrapper", "lto1"):
        ck.file(f"{cc}'s {prog}", compiler_file(cc, [], prog, "prog"))
    for lib in ("libasan.so", "libubsan.so", "libgcc.a", "libc.so.6", "libm.so.6"):
        ck.file(f"{cc}'s {lib}", compiler_file(cc, [], lib))
    if shutil.which(args.fuzz_cc):
        r = run([args.fuzz_cc, "-print-runtime-dir"])
        rtdir = Path(r.stdout.strip())
        for lib in ("fuzzer", "asan", "ubsan_standalone"):
            p = rtdir / f"libclang_rt.{lib}-x86_64.a"
            ck.file(f"{args.fuzz_cc}'s {p.name}", str(p) if p.exists() else None)
    arm_flags = shlex.split(args.arm_flags)
    for lib in ("libc_nano.a", "libm.a", "libgcc.a", "nano.specs"):
        ck.file(f"{args.arm_cc}'s {lib}", compiler_file(args.arm_cc, arm_flags, lib))
    for prog in ("cc1", "ld", "as"):
        ck.file(f"{args.arm_cc}'s {prog}", compiler_file(args.arm_cc, [], prog, "prog"))

    cflags = []
    for mod in args.pkg_config.split():
        r = run(["pkg-config", "--variable=pcfiledir", mod])
        pc = Path(r.stdout.strip()) / f"{mod}.pc" if r.returncode == 0 else None
        ck.file(f"pkg-config {mod}", str(pc) if pc and pc.exists() else None)
        cflags += shlex.split(run(["pkg-config", "--cflags", mod]).stdout)
        for tok in shlex.split(run(["pkg-config", "--libs", mod]).stdout):
            if tok.startswith("-l"):
                name = tok[2:]
                p = compiler_file(cc, [], f"lib{name}.so") or compiler_file(cc, [], f"lib{name}.a")
                ck.file(f"library -l{name} ({mod})", p)
    for h, p in headers(cc, cflags, ["check.h", "glib.h", "math.h"]).items():
        ck.file(f"header <{h}>", p)

    seen = set()
    n_elf = 0
    for exe in elf_files(args.build):
        n_elf += 1
        for lib in shared_libs(exe, seen):
            ck.file(f"shared library of {exe.relative_to(args.build)}", lib)

    # Python: a venv on Debian's interpreter holding exactly the pinned closure.
    cfg = Path(args.venv) / "pyvenv.cfg"
    if not cfg.exists():
        ck.problems.append(f"venv {args.venv}: missing (tools/deps.sh makes it)")
    else:
        exe = re.search(r"^executable\s*=\s*(\S+)", cfg.read_text(), re.M)
        ck.file("venv's base interpreter", exe.group(1) if exe else None)
        # --all: wheel is pinned (it builds the project's own package, installed editable
        # beside the pins); pip and setuptools are the venv's own, from Debian's python3-venv.
        r = run([str(Path(args.venv) / "bin" / "python"), "-m", "pip", "freeze", "--all",
                 "--exclude-editable", "--disable-pip-version-check"])
        norm = lambda s: {re.sub(r"[-_.]+", "-", ln.strip().lower()) for ln in s.splitlines()
                          if ln.strip() and not ln.startswith("#")}
        have = {p for p in norm(r.stdout) if not p.startswith(("pip==", "setuptools=="))}
        want = norm((ROOT / "requirements.txt").read_text())
        for extra in sorted(have - want):
            ck.problems.append(f"venv: {extra} is installed but not pinned in requirements.txt")
        for miss in sorted(want - have):
            ck.problems.append(f"venv: {miss} is pinned in requirements.txt but not installed")

    if args.verbose:
        for what, path, pkg, ok in ck.rows:
            print(f"{'ok ' if ok else 'BAD'} {what:<52} {pkg:<28} {path}")
    print(f"check_deps: {len(ck.rows)} files resolved ({n_elf} built ELF files' shared "
          f"libraries among them) against {len(listed)} listed packages "
          f"({len(allowed)} with their closure and the base)")
    for p in ck.problems:
        print(f"check_deps: {p}")
    if ck.problems:
        print(f"check_deps: {len(ck.problems)} problem(s); add the package to APT_PKGS in "
              "tools/deps.sh (or make its use optional with a one-line reason)")
        return 1
    print("check_deps: every external program and library is installed by tools/deps.sh")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("check_deps: interrupted", file=sys.stderr)
        sys.exit(130)
