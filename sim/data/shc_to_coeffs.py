#!/usr/bin/env python3
"""Convert the IGRF-14 .shc file shipped with ppigrf into sim/data/igrf14coeffs.txt.

Run once (the output is committed as data):
    .venv/bin/python sim/data/shc_to_coeffs.py > sim/data/igrf14coeffs.txt

The .shc file lists Gauss coefficients at 5-year epochs 1900..2030; its last column (2030)
is the 2025 model extrapolated with the IGRF-14 secular variation (SV) over 5 years, so the
SV is recovered exactly as (c2030 - c2025) / 5.  The output keeps the epochs 1900..2025 and
the SV column, as the IAGA table does.
"""
import argparse
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = os.path.join(os.path.dirname(__file__), "..", "..", ".venv", "lib", "python3.11",
                           "site-packages", "ppigrf", "IGRF14.shc")
    ap.add_argument("--shc", default=default, help="path of IGRF14.shc (default: ppigrf's)")
    args = ap.parse_args()

    rows = []
    header = None
    epochs = None
    with open(args.shc) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            if header is None:
                header = [int(x) for x in line.split()[:5]]
                continue
            if epochs is None:
                epochs = [float(x) for x in line.split()]
                continue
            tok = line.split()
            rows.append((int(tok[0]), int(tok[1]), [float(x) for x in tok[2:]]))
    nmin, nmax, ntimes = header[0], header[1], header[2]
    if nmin != 1 or len(epochs) != ntimes or epochs[-1] - epochs[-2] != 5.0:
        sys.exit("unexpected .shc layout")
    out = sys.stdout
    out.write("# IGRF-14 Gauss coefficients (Schmidt semi-normalized), degree 1..13.\n")
    out.write("# Source: IAGA Division V Working Group V-MOD, International Geomagnetic Reference\n")
    out.write("#   Field, 14th generation (IGRF-14, 2024; doi:10.5281/zenodo.14012302), as\n")
    out.write("#   distributed in the ppigrf package, file IGRF14.shc; converted by\n")
    out.write("#   sim/data/shc_to_coeffs.py (the SV column = (2030 column - 2025 column) / 5).\n")
    out.write("# Reference radius a = 6371.2 km.\n")
    out.write("# Units: coefficients in nT at each epoch; sv in nT/yr, valid 2025.0..2030.0.\n")
    out.write("# Format (whitespace separated, '#' starts a comment line):\n")
    out.write("#   nmax <N>\n")
    out.write("#   epochs <e_1> ... <e_K>            decimal years, increasing\n")
    out.write("#   sv_until <year>                   last year the SV extrapolation is valid\n")
    out.write("#   <g|h> <n> <m> <c(e_1)> ... <c(e_K)> <sv>   one line per coefficient, 0<=m<=n,\n")
    out.write("#                                     h only for m >= 1 (h_n0 = 0)\n")
    keep = epochs[:-1]
    out.write(f"nmax {nmax}\n")
    out.write("epochs " + " ".join(f"{e:.1f}" for e in keep) + "\n")
    out.write(f"sv_until {epochs[-1]:.1f}\n")

    def fmt(x):
        s = f"{x:.2f}"
        return "0.00" if s == "-0.00" else s

    for n, m, vals in rows:
        kind = "g" if m >= 0 else "h"
        sv = (vals[-1] - vals[-2]) / 5.0
        out.write(f"{kind} {n:2d} {abs(m):2d} " + " ".join(fmt(v) for v in vals[:-1])
                  + f" {fmt(sv)}\n")


if __name__ == "__main__":
    main()
