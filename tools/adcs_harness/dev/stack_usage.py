#!/usr/bin/env python3
"""Worst-case stack depth of a firmware image from GCC's -fcallgraph-info=su output.

Reads every .ci file under a directory, builds the call graph with each function's own
frame size, and prints the deepest path from each root (main and the interrupt handlers).
A cycle in the graph (recursion, forbidden in the firmware) or an indirect call is an error,
because the bound would then not be a bound.
"""
import argparse
import re
import sys
from pathlib import Path

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "[^"]*?\\n[^"]*?\\n(\d+) bytes \(([^)]*)\)')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')


def ci_files(paths):
    for p in paths:
        if p.is_dir():
            yield from sorted(p.rglob("*.ci"))
        else:
            yield p


def load(ci_dir):
    """ci_dir: a directory (every .ci below it) or a list of .ci files / directories."""
    frames, calls = {}, {}
    paths = [ci_dir] if isinstance(ci_dir, Path) else list(ci_dir)
    for ci in ci_files(paths):
        text = ci.read_text(errors="replace")
        for name, size, kind in NODE.findall(text):
            frames[name] = max(frames.get(name, 0), int(size))
            if "dynamic" in kind:
                frames[name] = -int(size)  # unbounded (alloca / VLA)
        for src, dst in EDGE.findall(text):
            calls.setdefault(src, set()).add(dst)
    return frames, calls


def worst(fn, frames, calls, stack, memo, problems):
    if fn in memo:
        return memo[fn]
    if fn in stack:
        problems.append("recursion: " + " -> ".join(stack[stack.index(fn):] + [fn]))
        return 0, [fn]
    own = frames.get(fn)
    if own is None:
        own = 0  # library routine without call-graph info (libgcc/libm leaf): counted as 0
    if own < 0:
        problems.append(f"dynamic stack in {fn}")
        own = -own
    if fn == "__indirect_call" and not calls.get(fn):
        problems.append("indirect call: " + (stack[-1] if stack else "?"))
    best, path = 0, []
    stack.append(fn)
    for callee in sorted(calls.get(fn, ())):
        d, p = worst(callee, frames, calls, stack, memo, problems)
        if d > best:
            best, path = d, p
    stack.pop()
    memo[fn] = (own + best, [fn] + path)
    return memo[fn]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("ci", type=Path, nargs="+",
                    help=".ci files of one image, or directories holding them")
    ap.add_argument("--root", action="append", default=[], help="entry functions (default main)")
    ap.add_argument("--limit", type=int, default=0, help="fail if the worst case exceeds this [bytes]")
    ap.add_argument("--indirect", action="append", default=[],
                    help="function an indirect call may reach (e.g. the HAL operations); "
                         "indirect calls are then bounded by the deepest of them")
    args = ap.parse_args()
    missing = [str(p) for p in args.ci if not p.exists()]
    if missing:
        ap.error("no such file or directory: " + ", ".join(missing))
    frames, calls = load(args.ci)
    if args.indirect:
        missing = [f for f in args.indirect if f not in frames]
        if missing:
            ap.error("indirect targets not in the call graph: " + ", ".join(missing))
        calls["__indirect_call"] = set(args.indirect)
        frames["__indirect_call"] = 0
    if not frames:
        ap.error("no .ci call-graph files given (build with -fcallgraph-info=su)")
    roots = args.root or ["main"]
    problems, worst_all = [], 0
    for r in roots:
        if r not in frames:
            ap.error(f"root function {r} not found in the call graph")
        depth, path = worst(r, frames, calls, [], {}, problems)
        worst_all = max(worst_all, depth)
        print(f"stack: worst case from {r}: {depth} bytes via {' -> '.join(path)}")
    bad = problems
    for p in sorted(set(bad)):
        print("stack: " + p, file=sys.stderr)
    if args.limit and worst_all > args.limit:
        print(f"stack: {worst_all} bytes exceeds the {args.limit} byte stack", file=sys.stderr)
        return 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
