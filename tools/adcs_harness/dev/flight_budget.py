#!/usr/bin/env python3
"""Size report and budget check of a flight ELF: flash and static RAM against the
project's budgets, no heap, no soft-double helpers (double arithmetic) in the image."""
import argparse
import re
import subprocess
import sys

FLASH_SECTIONS = (".isr_vector", ".text", ".ARM.exidx", ".data")
RAM_SECTIONS = (".data", ".bss", ".noinit")
HEAP_SYMBOLS = {"malloc", "free", "calloc", "realloc", "_malloc_r", "_free_r", "_sbrk", "sbrk"}
SOFT_DOUBLE = re.compile(r"^__aeabi_(d\w+|[fil]2d|d2\w+)$|^__(add|sub|mul|div)df3$")


def sections(elf, tool_prefix):
    out = subprocess.run([tool_prefix + "size", "-A", elf], check=True, capture_output=True,
                         text=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sizes[parts[0]] = int(parts[1])
    return sizes


def symbols(elf, tool_prefix):
    out = subprocess.run([tool_prefix + "nm", elf], check=True, capture_output=True,
                         text=True).stdout
    return {line.split()[-1] for line in out.splitlines() if line.split()}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("elf")
    # 128 KiB: the STM32F405's sectors 0-4 (4 x 16 KiB + 64 KiB), so that the 128 KiB sectors
    # stay free for a second image (A/B update) and the stored parameter set.  Was 64 KiB
    # until the TCU link manager and its DBC codec (5.2 KB) joined the flight image.
    ap.add_argument("--flash-kib", type=float, default=128.0)
    ap.add_argument("--ram-kib", type=float, default=16.0)
    ap.add_argument("--tool-prefix", default="arm-none-eabi-")
    ap.add_argument("--name", default="flight")
    args = ap.parse_args()
    try:
        sz = sections(args.elf, args.tool_prefix)
        syms = symbols(args.elf, args.tool_prefix)
    except (OSError, subprocess.CalledProcessError) as e:
        ap.error(f"cannot read {args.elf}: {e}")
    flash = sum(sz.get(s, 0) for s in FLASH_SECTIONS)
    ram = sum(sz.get(s, 0) for s in RAM_SECTIONS)
    stack = sz.get(".stack", 0)
    ok = True
    print(f"{args.name}: flash {flash} B ({flash / 1024:.1f} of {args.flash_kib:g} KiB), "
          f"static RAM {ram} B ({ram / 1024:.1f} of {args.ram_kib:g} KiB) "
          f"+ stack reserve {stack} B")
    if flash > args.flash_kib * 1024:
        print(f"{args.name}: FLASH BUDGET EXCEEDED", file=sys.stderr)
        ok = False
    if ram > args.ram_kib * 1024:
        print(f"{args.name}: RAM BUDGET EXCEEDED", file=sys.stderr)
        ok = False
    heap = sorted(HEAP_SYMBOLS & syms)
    if heap:
        print(f"{args.name}: heap symbols in the image: {', '.join(heap)}", file=sys.stderr)
        ok = False
    dbl = sorted(s for s in syms if SOFT_DOUBLE.match(s))
    if dbl:
        print(f"{args.name}: soft-double helpers in the image: {', '.join(dbl)}", file=sys.stderr)
        ok = False
    print(f"{args.name}: no heap, no soft-double helpers: {'yes' if not heap and not dbl else 'NO'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
