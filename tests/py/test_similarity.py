"""tools/adcs_harness/report/similarity.py against the paper's Tables 1-3 (paper 000) and against physics.

Where the paper's printed numbers disagree with its own parameters or formulas, the test
asserts what physics gives and records the paper's value beside it:
- K_J: Table 1 prints 35, but its own J values give 20/0.59 = 33.9 (35 would need a
  0.571 kg m^2 model).  With 33.9, K_komega = 11.3, not the printed 11.5 (and the model
  k_omega 8.8e-4 rather than 8.7e-4); every other factor rounds to the printed value.
- k_S: 0.004/3.8 = 1.05e-3, printed to one digit as 0.001 (5 % off).
- time row: 2 h / K_t with the printed factors is 0.66 h; the printed 0.67 is 2/3.0 (the
  rounded K_t), or what K_J = 33.9 gives.  No single set of factors reproduces Table 3.
- torque row: 2.0e-4/3.8 = 5.26e-5, printed 5.3e-5: consistent.  K_M = K_J K_omega0^2
  equals K_L K_B exactly, as torque = dipole x field requires.
"""
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from adcs_harness.report import similarity as sim

TOOL = Path(__file__).resolve().parents[2] / "tools" / "adcs_harness" / "report" / "similarity.py"


def rounds_to(value, printed, digits):
    """True if value printed with `digits` significant digits equals `printed`."""
    return float(f"{value:.{digits - 1}e}") == pytest.approx(printed, rel=1e-9)


def test_table1_base_factors_from_parameters():
    f = sim.paper_factors_from_parameters()
    assert f.K_B == pytest.approx(0.9)
    assert rounds_to(f.K_L, 4.22, 3)
    # physics: 20/0.59; the paper prints 35
    assert f.K_J == pytest.approx(20.0 / 0.59)
    assert rounds_to(f.K_J, 33.9, 3)
    assert not rounds_to(f.K_J, 35.0, 2)
    assert 20.0 / 35.0 == pytest.approx(0.571, abs=1e-3)


def test_table2_from_the_papers_printed_base_factors():
    f = sim.paper_factors_as_printed()
    t = f.table2()
    for k, printed in sim.PAPER_TABLE2.items():
        digits = 1 if printed == 1.0 else len(f"{printed:g}".replace(".", "").lstrip("0"))
        assert rounds_to(t[k], printed, max(digits, 2)), (k, t[k], printed)


def test_table2_from_the_papers_parameters():
    f = sim.paper_factors_from_parameters()
    assert rounds_to(f.K_omega0, 0.33, 2)
    assert rounds_to(f.K_t, 3.0, 2)
    assert f.K_phi == 1.0
    assert f.K_omega == f.K_omega0
    assert rounds_to(f.K_M, 3.8, 2) and rounds_to(f.K_kS, 3.8, 2)
    # physics: 11.3 (the paper's 11.5 follows from its K_J = 35)
    assert rounds_to(f.K_komega, 11.3, 3)
    assert not rounds_to(f.K_komega, 11.5, 3)


def test_formulas_are_physics():
    """Independent of the paper: torque L B ~ J omega0^2 and time ~ 1/omega0."""
    f = sim.ScaleFactors(K_J=7.0, K_B=0.3, K_L=2.5)
    # a model whose J omega0^2 equals L B when the full scale's does
    J, B, L = 20.0, 4.5e-5, 7.0
    w0 = math.sqrt(L * B / J)
    w0_model = math.sqrt((L / f.K_L) * (B / f.K_B) / (J / f.K_J))
    assert w0 / w0_model == pytest.approx(f.K_omega0, rel=1e-12)
    assert f.K_M == pytest.approx(f.K_L * f.K_B, rel=1e-12)
    assert f.K_t * f.K_omega0 == pytest.approx(1.0)
    # gains: k_S has the unit of a torque, k_omega of torque * time
    assert f.K_kS == pytest.approx(f.K_M)
    assert f.K_komega == pytest.approx(f.K_M * f.K_t)


def test_table3_conversions():
    """No single set of factors reproduces all of Table 3: with the printed factors
    (K_J = 35) the time row is 2 h / 3.04 = 0.66 h (the printed 0.67 is 2/3.0, the rounded
    K_t); with the factors of the paper's own parameters (K_J = 33.9) the time row is 0.67 h
    but the rate gain is 8.8e-4 (printed 8.7e-4)."""
    f = sim.paper_factors_as_printed()
    g = sim.paper_factors_from_parameters()
    for k in (f, g):
        assert rounds_to(k.to_model("omega", 0.3), 0.9, 1)
        assert rounds_to(k.to_model("M", 2.0e-4), 5.3e-5, 2)      # torque row: consistent
        ks = k.to_model("k_S", 0.004)
        assert ks == pytest.approx(1.054e-3, rel=2e-3)            # physics
        assert rounds_to(ks, 0.001, 1)                            # the paper's one digit
        assert abs(ks - 0.001) / 0.001 > 0.04
    assert rounds_to(f.to_model("t", 2.0), 0.66, 2)               # not the printed 0.67
    assert rounds_to(2.0 / sim.PAPER_TABLE2["K_t"], 0.67, 2)
    assert rounds_to(g.to_model("t", 2.0), 0.67, 2)
    assert rounds_to(f.to_model("k_omega", 0.01), 8.7e-4, 2)      # 0.01/11.5
    assert rounds_to(g.to_model("k_omega", 0.01), 8.8e-4, 2)      # 0.01/11.34
    # angles are not scaled; round trips are exact
    assert f.to_model("phi", 0.1) == 0.1
    for q in sim.QUANTITIES:
        assert f.to_full(q, f.to_model(q, 1.234)) == pytest.approx(1.234, rel=1e-12)
    # orbital rate at 550 km: the model's "orbit" is 3x faster
    assert f.to_model("omega0", 1.0965e-3) == pytest.approx(1.0965e-3 / 0.3294, rel=1e-3)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "abc", None, True])
def test_bad_input_names_the_parameter(bad):
    with pytest.raises(sim.SimilarityError, match="J model"):
        sim.base_factors(J=(20.0, bad), B=(1.0, 1.0), L=(1.0, 1.0))
    with pytest.raises(sim.SimilarityError, match="K_B"):
        sim.ScaleFactors(K_J=1.0, K_B=bad, K_L=1.0)


def test_bad_conversion_input():
    f = sim.paper_factors_as_printed()
    with pytest.raises(sim.SimilarityError, match="quantity"):
        f.to_model("speed", 1.0)
    with pytest.raises(sim.SimilarityError, match="k_S"):
        f.to_model("k_S", "x")
    with pytest.raises(sim.SimilarityError, match="B"):
        sim.base_factors(J=(1, 1), B=5, L=(1, 1))
    assert f.to_model("omega", -0.3) < 0  # a signed quantity may be negative


def run(*args):
    return subprocess.run([sys.executable, str(TOOL), *args], capture_output=True, text=True)


def test_cli_help_and_json():
    r = run("--help")
    assert r.returncode == 0 and "--convert" in r.stdout
    r = run("--J", "20", "0.59", "--B", "4.5e-5", "5e-5", "--L", "7", "1.66",
            "--convert", "t=7200", "--convert", "omega=0.3", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["factors"]["K_J"] == pytest.approx(20 / 0.59)
    assert d["conversions"][0]["to"] == pytest.approx(7200 / d["factors"]["K_t"])
    r = run("--factors", "35", "0.9", "4.22", "--convert", "k_omega=8.7e-4", "--to", "full")
    assert r.returncode == 0 and "K_komega  11.5295" in r.stdout


@pytest.mark.parametrize("args,name", [
    (("--J", "0", "0.59", "--B", "1", "1", "--L", "1", "1"), "J"),
    (("--J", "20", "0.59", "--B", "abc", "1", "--L", "1", "1"), "B"),
    (("--J", "20", "0.59", "--B", "1", "1", "--L", "-7", "1"), "L"),
    (("--factors", "35", "nan", "4.22"), "--factors"),
    (("--paper", "--convert", "t=abc"), "t"),
    (("--paper", "--convert", "speed=1"), "speed"),
    (("--J", "20", "0.59"), "--B"),
])
def test_cli_errors_exit_nonzero_naming_the_parameter(args, name):
    r = run(*args)
    assert r.returncode != 0
    assert name in r.stderr and "error" in r.stderr
