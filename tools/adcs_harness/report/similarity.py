#!/usr/bin/env python3
"""Dynamic-similarity scaling between a full-scale spacecraft and its test-stand model
(paper 000, Tables 1-3).

Every factor is full scale / model (model value = full-scale value / K).  The base factors,
of independent dimension, are those of the moment of inertia J, the field B and the coil
dipole L.  Equating the magnetic torque L B with J omega0^2 (the only torque scale) gives the
derived factors of the paper's Table 2:

    K_omega0 = K_L^1/2 K_J^-1/2 K_B^1/2     K_t = 1/K_omega0     K_phi = 1
    K_omega  = K_omega0                     K_M = K_J K_omega0^2 (= K_L K_B)
    K_kS     = K_J K_omega0^2               K_komega = K_J K_omega0

Importable:
    >>> f = base_factors(J=(20, 0.59), B=(4.5e-5, 5e-5), L=(7, 1.66))
    >>> round(f.K_omega0, 3), f.to_model("t", 2.0)
Command line: ``python tools/adcs_harness/report/similarity.py --help``.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass

# Derived quantities: name -> (description, SI unit) ; the factor is a property below.
QUANTITIES = {
    "omega0": ("orbital rate", "rad/s"),
    "t": ("time", "s"),
    "phi": ("angle", "rad"),
    "omega": ("angular rate", "rad/s"),
    "M": ("torque", "N*m"),
    "k_S": ("angle gain", "N*m"),
    "k_omega": ("rate gain", "N*m*s"),
}

# The paper's own numbers (Tables 1-3), for comparison only.
PAPER_TABLE1 = {"J": (20.0, 0.59, 35.0), "B": (4.5e-5, 5e-5, 0.9), "L": (7.0, 1.66, 4.22)}
PAPER_TABLE2 = {"K_omega0": 0.33, "K_t": 3.0, "K_phi": 1.0, "K_omega": 0.33, "K_M": 3.8,
                "K_kS": 3.8, "K_komega": 11.5}
# quantity: (full scale, model, unit as printed)
PAPER_TABLE3 = {"omega": (0.3, 0.9, "deg/s"), "t": (2.0, 0.67, "h"), "M": (2.0e-4, 5.3e-5, "N*m"),
                "k_S": (0.004, 0.001, "N*m"), "k_omega": (0.01, 8.7e-4, "N*m*s")}


class SimilarityError(ValueError):
    """Bad input to the calculator; the message names the parameter."""


def check_positive(name: str, value) -> float:
    """A finite number > 0, else SimilarityError naming the parameter."""
    x = _finite(name, value)
    if x <= 0.0:
        raise SimilarityError(f"{name}: must be > 0, got {value!r}")
    return x


@dataclass(frozen=True)
class ScaleFactors:
    """Base factors (full scale / model) and the derived ones of Table 2."""
    K_J: float
    K_B: float
    K_L: float

    def __post_init__(self):
        for n in ("K_J", "K_B", "K_L"):
            object.__setattr__(self, n, check_positive(n, getattr(self, n)))

    @property
    def K_omega0(self) -> float:
        return math.sqrt(self.K_L * self.K_B / self.K_J)

    @property
    def K_t(self) -> float:
        return 1.0 / self.K_omega0

    @property
    def K_phi(self) -> float:
        return 1.0

    @property
    def K_omega(self) -> float:
        return self.K_omega0

    @property
    def K_M(self) -> float:
        return self.K_J * self.K_omega0 ** 2

    @property
    def K_kS(self) -> float:
        return self.K_J * self.K_omega0 ** 2

    @property
    def K_komega(self) -> float:
        return self.K_J * self.K_omega0

    _NAMES = {"omega0": "K_omega0", "t": "K_t", "phi": "K_phi", "omega": "K_omega", "M": "K_M",
              "k_S": "K_kS", "k_omega": "K_komega"}

    def factor(self, quantity: str) -> float:
        """Factor of one derived quantity (a key of QUANTITIES)."""
        if quantity not in self._NAMES:
            raise SimilarityError(
                f"quantity: unknown {quantity!r}; one of {', '.join(QUANTITIES)}")
        return getattr(self, self._NAMES[quantity])

    def to_model(self, quantity: str, full_value) -> float:
        v = _finite(quantity, full_value)
        return v / self.factor(quantity)

    def to_full(self, quantity: str, model_value) -> float:
        v = _finite(quantity, model_value)
        return v * self.factor(quantity)

    def table2(self) -> dict:
        return {"K_J": self.K_J, "K_B": self.K_B, "K_L": self.K_L,
                **{k: getattr(self, k) for k in PAPER_TABLE2}}


def _finite(name: str, value) -> float:
    # Converted values may be negative or zero (a rate, an angle), only not NaN/text.
    if isinstance(value, bool):
        raise SimilarityError(f"{name}: expected a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise SimilarityError(f"{name}: expected a number, got {value!r}") from None
    if not math.isfinite(x):
        raise SimilarityError(f"{name}: must be finite, got {value!r}")
    return x


def base_factors(J, B, L) -> ScaleFactors:
    """Factors from (full scale, model) pairs of J [kg*m^2], B [T], L [A*m^2]."""
    vals = {}
    for name, pair in (("J", J), ("B", B), ("L", L)):
        try:
            full, model = pair
        except (TypeError, ValueError):
            raise SimilarityError(f"{name}: expected (full scale, model), got {pair!r}") from None
        vals[name] = (check_positive(f"{name} full scale", full),
                      check_positive(f"{name} model", model))
    return ScaleFactors(K_J=vals["J"][0] / vals["J"][1], K_B=vals["B"][0] / vals["B"][1],
                        K_L=vals["L"][0] / vals["L"][1])


def paper_factors_as_printed() -> ScaleFactors:
    """The paper's rounded base factors K_J = 35, K_B = 0.9, K_L = 4.22 (Table 2 header)."""
    return ScaleFactors(K_J=35.0, K_B=0.9, K_L=4.22)


def paper_factors_from_parameters() -> ScaleFactors:
    """The base factors the paper's own Table 1 parameters give (K_J = 20/0.59 = 33.9)."""
    return base_factors(**{k: v[:2] for k, v in PAPER_TABLE1.items()})


# ---- command line ------------------------------------------------------------------------

def _num(name):
    def conv(text):
        try:
            return check_positive(name, text)
        except SimilarityError as e:
            raise argparse.ArgumentTypeError(str(e)) from None
    return conv


def _conversion(text):
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"--convert: expected QUANTITY=VALUE, got {text!r}")
    q, v = text.split("=", 1)
    if q not in QUANTITIES:
        raise argparse.ArgumentTypeError(
            f"--convert: unknown quantity {q!r}; one of {', '.join(QUANTITIES)}")
    try:
        return q, _finite(q, v)
    except SimilarityError as e:
        raise argparse.ArgumentTypeError(f"--convert: {e}") from None


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="similarity.py",
        description="Similarity scaling between a full-scale spacecraft and its stand model "
                    "(paper 000, Tables 1-3). Factors are full scale / model.",
        epilog="examples:\n"
               "  similarity.py --J 20 0.59 --B 4.5e-5 5e-5 --L 7 1.66\n"
               "  similarity.py --factors 35 0.9 4.22 --convert t=7200 --convert k_omega=0.01\n"
               "  similarity.py --paper --convert omega=0.3 --to full --json\n"
               f"quantities: {', '.join(f'{k} ({v[0]})' for k, v in QUANTITIES.items())}",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--paper", action="store_true",
                     help="use the paper's Table 1 parameters (J 20/0.59, B 4.5e-5/5e-5, L 7/1.66)")
    src.add_argument("--factors", nargs=3, metavar=("K_J", "K_B", "K_L"), type=_num("--factors"),
                     help="give the base factors directly")
    src.add_argument("--J", nargs=2, metavar=("FULL", "MODEL"), type=_num("J"),
                     help="moment of inertia [kg*m^2], full scale and model")
    ap.add_argument("--B", nargs=2, metavar=("FULL", "MODEL"), type=_num("B"),
                    help="geomagnetic induction [T], full scale and model")
    ap.add_argument("--L", nargs=2, metavar=("FULL", "MODEL"), type=_num("L"),
                    help="coil dipole [A*m^2], full scale and model")
    ap.add_argument("--convert", action="append", default=[], type=_conversion,
                    metavar="QUANTITY=VALUE", help="convert a value (repeatable)")
    ap.add_argument("--to", choices=("model", "full"), default="model",
                    help="direction of --convert (default: full scale -> model)")
    ap.add_argument("--json", action="store_true", help="print JSON instead of a table")
    return ap


def main(argv=None) -> int:
    ap = build_parser()
    a = ap.parse_args(argv)
    try:
        if a.paper:
            f = paper_factors_from_parameters()
        elif a.factors is not None:
            names = ("K_J", "K_B", "K_L")
            f = ScaleFactors(**dict(zip(names, a.factors)))
        else:
            if a.B is None or a.L is None:
                ap.error("--J needs --B and --L as well")
            f = base_factors(J=a.J, B=a.B, L=a.L)
        conv = []
        for q, v in a.convert:
            out = f.to_model(q, v) if a.to == "model" else f.to_full(q, v)
            conv.append({"quantity": q, "from": v, "to": out, "direction": a.to,
                         "factor": f.factor(q)})
    except SimilarityError as e:
        print(f"similarity.py: error: {e}", file=sys.stderr)
        return 2
    if a.json:
        print(json.dumps({"factors": f.table2(), "conversions": conv}, indent=2))
    else:
        for k, v in f.table2().items():
            print(f"{k:9s} {v:.6g}")
        for c in conv:
            way = "full scale -> model" if c["direction"] == "model" else "model -> full scale"
            print(f"{c['quantity']}: {c['from']:.6g} -> {c['to']:.6g} "
                  f"(K = {c['factor']:.6g}, {way}; the unit is kept as given)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
