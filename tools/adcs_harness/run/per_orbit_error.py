#!/usr/bin/env python3
"""The worst attitude error of each orbit of a SIL run: max att_err_deg of sil.csv per orbit,
the orbits counted from the run's start by the unwrapped argument of latitude u_rad (the
truth's: an orbit is one turn of u, whatever the period).

  tools/adcs_harness/run/per_orbit_error.py out/default            # every orbit
  tools/adcs_harness/run/per_orbit_error.py run/sil.csv --orbits 3 10 20 30 40 49
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path


def per_orbit_max(csv_path: Path) -> list[float]:
    """Max att_err_deg per whole or partial orbit (index 0 = the first orbit)."""
    return [o["max_deg"] for o in per_orbit_stats(csv_path)]


def per_orbit_stats(csv_path: Path) -> list[dict]:
    """Per whole or partial orbit (index 0 = the first): {orbit, t_start_s, t_end_s, max_deg,
    mean_deg, whole}, streamed (the memory does not grow with the run)."""
    with open(csv_path, newline="") as f:
        rd = csv.reader(f)
        head = next(rd, None)
        if head is None or "u_rad" not in head or "att_err_deg" not in head:
            raise ValueError(f"{csv_path}: no u_rad / att_err_deg columns")
        iu, ie = head.index("u_rad"), head.index("att_err_deg")
        it = head.index("t_s") if "t_s" in head else None
        out: list[dict] = []
        u0 = prev = None
        turns = 0.0
        for j, row in enumerate(rd):
            u, err = float(row[iu]), float(row[ie])
            t = float(row[it]) if it is not None else float(j)
            if prev is None:
                u0 = prev = u
            d = u - prev
            turns += d - 2.0 * math.pi * round(d / (2.0 * math.pi))  # unwrap
            prev = u
            k = int(math.floor(turns / (2.0 * math.pi)))
            while len(out) <= k:
                out.append({"orbit": len(out), "t_start_s": t, "t_end_s": t, "max_deg": -math.inf,
                            "sum": 0.0, "n": 0, "whole": False})
            o = out[k]
            o["t_end_s"] = t
            if math.isfinite(err):
                o["max_deg"] = max(o["max_deg"], err)
                o["sum"] += err
                o["n"] += 1
    for i, o in enumerate(out):
        o["whole"] = i + 1 < len(out)  # the last orbit is the run's partial one
        o["mean_deg"] = o.pop("sum") / o["n"] if o["n"] else math.nan
        o.pop("n")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Worst attitude error per orbit of a SIL run "
                                             "(sil.csv: att_err_deg, orbits from u_rad).")
    ap.add_argument("run", type=Path, help="a run's output directory or its sil.csv")
    ap.add_argument("--orbits", type=int, nargs="+", metavar="K",
                    help="print only these orbits (0 = the first)")
    args = ap.parse_args(argv)
    path = args.run / "sil.csv" if args.run.is_dir() else args.run
    try:
        worst = per_orbit_max(path)
    except OSError as e:
        print(f"per_orbit_error: {path}: {e.strerror}", file=sys.stderr)
        return 1
    except (ValueError, IndexError) as e:
        print(f"per_orbit_error: {path}: {e}", file=sys.stderr)
        return 1
    ks = args.orbits if args.orbits else range(len(worst))
    print("orbit max_att_err_deg")
    for k in ks:
        v = worst[k] if 0 <= k < len(worst) else math.nan
        print(f"{k:5d} {v:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
