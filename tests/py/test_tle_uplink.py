"""tools/adcs_harness/uplink/tle_uplink.py: a TLE into the firmware's orbit.* parameters, and the same elements as
a run-time ground command the firmware accepts or refuses (adcs_sil1 --command-params, the
host ground segment calling adcs_app_set_params).  Truth: the python sgp4 package (the
Brouwer mean motion it recovers, its GMST, its positions over a day), the IERS ERA formula
written here, an independent J2-secular Kepler propagator written here, and the firmware's own
accounting (--fw-stats, written by the firmware side)."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from sgp4.api import WGS72, Satrec
from sgp4.earth_gravity import wgs72
from sgp4.io import twoline2rv
from sgp4.propagation import gstime

from conftest import BUILD, ROOT

TOOL = ROOT / "tools" / "adcs_harness" / "uplink" / "tle_uplink.py"
SIL1 = BUILD / "host" / "sil" / "adcs_sil1"
MU = 3.986004418e14
TLES = {
    "sso": ("1 99001U 26001A   26001.50000000  .00000500  00000-0  25000-4 0  9998",
            "2 99001  97.6000  45.0000 0012000  90.0000 270.1000 15.05000000    16"),
    "iss": ("1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927",
            "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537"),
    "eccentric": ("1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753",
                  "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667"),
}


def tool(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True,
                          text=True, timeout=60)


def scn_values(out):
    vals = {}
    for ln in out.splitlines():
        key, rest = ln.split("=", 1)
        vals[key.strip()[len("fw.orbit."):]] = float(rest.split()[0])
    return vals


def fix(line):
    """The line with its checksum recomputed (so that the field check is what refuses it)."""
    return line[:68] + str(sum(int(c) if c.isdigit() else c == "-" for c in line[:68]) % 10)


def era(jd):
    return 2 * math.pi * ((0.7790572732640 + 1.00273781191135448 * (jd - 2451545.0)) % 1.0)


def test_help():
    p = tool("--help")
    assert p.returncode == 0 and "--epoch-jd" in p.stdout and "--format" in p.stdout


@pytest.mark.parametrize("name", sorted(TLES))
def test_elements_are_sgp4s_mean_elements_in_N(name):
    l1, l2 = TLES[name]
    p = tool(l1, l2)
    assert p.returncode == 0, p.stderr
    v = scn_values(p.stdout)
    sat = Satrec.twoline2rv(l1, l2, WGS72)
    jd = sat.jdsatepoch + sat.jdsatepochF
    # the firmware's n0 = sqrt(mu / a^3) is SGP4's Brouwer mean motion (sat.a: SGP4's Brouwer
    # semi-major axis in WGS-72 earth radii, n = ke a^-1.5)
    xke = 60.0 / math.sqrt(6378.135 ** 3 / 398600.8)
    n_brouwer = xke / sat.a ** 1.5 / 60.0
    assert math.sqrt(MU / v["sma_m"] ** 3) == pytest.approx(n_brouwer, rel=2e-9)
    # e, w, M: SGP4's mean ones with its J3 long-period terms at the epoch (sat.aycof,
    # sat.xlcof: the package's own coefficients, from its pure-python model)
    lp = twoline2rv(l1, l2, wgs72)
    temp = 1.0 / (sat.a * (1.0 - sat.ecco ** 2))
    ex = sat.ecco * math.cos(sat.argpo)
    ey = sat.ecco * math.sin(sat.argpo) + temp * lp.aycof
    assert v["ecc"] == pytest.approx(math.hypot(ex, ey), rel=1e-8)
    assert (v["argp_deg"] - math.degrees(math.atan2(ey, ex)) + 180) % 360 - 180 == \
        pytest.approx(0.0, abs=1e-4)
    assert math.radians(v["inc_deg"]) == pytest.approx(sat.inclo, abs=1e-9)
    # moved to the whole second: at most 0.5 s of the secular rates
    dt = (v["epoch_jd_day"] + v["epoch_jd_frac"] - 0.5 / 86400 - jd) * 86400.0
    assert abs(dt) <= 0.5 + 1e-3
    s = v["epoch_jd_frac"] * 86400.0 - 0.5  # the middle of a whole second
    assert abs(s - round(s)) < 1e-3
    node = math.degrees(sat.nodeo - (gstime(jd) - era(jd)))
    assert (v["raan_deg"] - node + 180) % 360 - 180 == pytest.approx(0.0, abs=1e-4 + 1e-6 * abs(dt))
    lam = math.degrees(sat.argpo + sat.mo + temp * lp.xlcof * ex + n_brouwer * dt)
    # (the J2 part of the rates over <= 0.5 s: < 1e-4 deg)
    assert (v["argp_deg"] + v["ma0_deg"] - lam + 180) % 360 - 180 == pytest.approx(0.0, abs=1e-4)
    assert v["j2"] == 1 and v["epoch_t_s"] == 0


def kepler_j2_secular(v, t_s):
    """The on-board model (first-order secular J2 on mean elements), written here."""
    a, e, i = v["sma_m"], v["ecc"], math.radians(v["inc_deg"])
    n0 = math.sqrt(MU / a ** 3)
    p = a * (1 - e * e)
    k = 1.5 * 1.08262668e-3 * (6378.137e3 / p) ** 2
    raan = math.radians(v["raan_deg"]) - k * n0 * math.cos(i) * t_s
    argp = math.radians(v["argp_deg"]) + k * n0 * (2 - 2.5 * math.sin(i) ** 2) * t_s
    m = math.radians(v["ma0_deg"]) + n0 * (1 + k * math.sqrt(1 - e * e) *
                                           (1 - 1.5 * math.sin(i) ** 2)) * t_s
    E = m
    for _ in range(50):
        E -= (E - e * math.sin(E) - m) / (1 - e * math.cos(E))
    xp, yp = a * (math.cos(E) - e), a * math.sqrt(1 - e * e) * math.sin(E)
    co, so, cw, sw, ci, si = (math.cos(raan), math.sin(raan), math.cos(argp), math.sin(argp),
                              math.cos(i), math.sin(i))
    px = np.array([co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si])
    qx = np.array([-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si])
    return xp * px + yp * qx


def sgp4_N_and_on_board(name, t_min):
    """(SGP4's positions in N [m], the on-board model's from the tool's elements) at t_min."""
    l1, l2 = TLES[name]
    v = scn_values(tool(l1, l2).stdout)
    sat = Satrec.twoline2rv(l1, l2, WGS72)
    t_epoch = (v["epoch_jd_day"] + v["epoch_jd_frac"] - 0.5 / 86400 - sat.jdsatepoch
               - sat.jdsatepochF) * 86400.0
    rs, rf = [], []
    for tm in t_min:
        jd = sat.jdsatepoch + sat.jdsatepochF + tm / 1440.0
        err, r, _ = sat.sgp4_tsince(float(tm))
        assert err == 0
        g = gstime(jd) - era(jd)
        rs.append(1e3 * np.array([math.cos(g) * r[0] + math.sin(g) * r[1],
                                  -math.sin(g) * r[0] + math.cos(g) * r[1], r[2]]))
        rf.append(kepler_j2_secular(v, tm * 60.0 - t_epoch))
    return np.array(rs), np.array(rf)


@pytest.mark.parametrize("name,tol_km", [("sso", 7.0), ("iss", 7.0)])
def test_on_board_model_at_the_epoch_lacks_only_short_period_terms(name, tol_km):
    """Over the first orbit the on-board model is off SGP4 by the J2 short-period terms only
    (sso: 6.1 km, radial: SGP4's mean radius is 4.5 km above the Kepler one of its mean
    motion, plus the 2u term).  Handing SGP4's Brouwer e, w, M without its J3 long-period
    terms (the frozen eccentricity, 1.07e-3 here) was 16 km off at the epoch (14.8 km
    along-track, 2 a de)."""
    rs, rf = sgp4_N_and_on_board(name, np.linspace(0.0, 100.0, 41))
    worst = np.linalg.norm(rs - rf, axis=1).max()
    print(f"{name}: first orbit, on-board model vs SGP4: max {worst / 1e3:.2f} km")
    assert worst < tol_km * 1e3


@pytest.mark.parametrize("name,tol_km", [("sso", 25.0), ("iss", 25.0), ("eccentric", 25.0)])
def test_on_board_model_follows_sgp4_over_a_day(name, tol_km):
    """What the firmware will fly from these elements stays within the J2 short-period and
    J3 terms it does not model (10-20 km) of SGP4 over a day: osculating elements, or the
    Kozai mean motion taken as the mean motion, drift far more (checked)."""
    l1, l2 = TLES[name]
    v = scn_values(tool(l1, l2).stdout)
    sat = Satrec.twoline2rv(l1, l2, WGS72)
    t_epoch = (v["epoch_jd_day"] + v["epoch_jd_frac"] - 0.5 / 86400 - sat.jdsatepoch
               - sat.jdsatepochF) * 86400.0
    worst, worst_kozai = 0.0, 0.0
    n_kozai = sat.no_kozai / 60.0
    vk = dict(v, sma_m=(MU / n_kozai ** 2) ** (1 / 3))
    for t_min in np.linspace(0, 1440, 97):
        jd = sat.jdsatepoch + sat.jdsatepochF + t_min / 1440.0
        err, r, _ = sat.sgp4_tsince(float(t_min))
        assert err == 0
        g = gstime(jd) - era(jd)  # TEME -> N, as the tool and the plant turn it
        rn = 1e3 * np.array([math.cos(g) * r[0] + math.sin(g) * r[1],
                             -math.sin(g) * r[0] + math.cos(g) * r[1], r[2]])
        t = t_min * 60.0 - t_epoch
        worst = max(worst, np.linalg.norm(kepler_j2_secular(v, t) - rn))
        worst_kozai = max(worst_kozai, np.linalg.norm(kepler_j2_secular(vk, t) - rn))
    print(f"{name}: on-board model vs SGP4 over a day: max {worst / 1e3:.2f} km "
          f"(Kozai n taken as mean motion: {worst_kozai / 1e3:.1f} km)")
    assert worst < tol_km * 1e3
    assert worst_kozai > 2 * worst


@pytest.mark.parametrize("args,msg", [
    ([TLES["sso"][0][:-1] + "0", TLES["sso"][1]], "TLE line 1: bad checksum"),
    ([TLES["sso"][0], TLES["sso"][1][:50]], "TLE line 2: bad length"),
    ([TLES["sso"][0], fix(TLES["sso"][1][:10] + "X" + TLES["sso"][1][11:])], "bad field"),
    ([fix(TLES["sso"][0][:55] + "O" + TLES["sso"][0][56:]), TLES["sso"][1]], "bad field"),
    (["/nonexistent/x.tle"], "cannot read"),
    ([TLES["sso"][0], TLES["sso"][1], "--epoch-t-s", "-3"], "--epoch-t-s wants"),
    ([TLES["sso"][0], TLES["sso"][1], "--epoch-jd", "nan"], "--epoch-jd wants"),
    ([TLES["sso"][0], TLES["sso"][1], "extra"], "give a TLE file or the two lines"),
])
def test_bad_input_one_line_no_traceback(args, msg):
    p = tool(*args)
    assert p.returncode != 0 and msg in p.stderr, p.stderr
    assert "Traceback" not in p.stderr and p.stdout == ""


def test_tle_file_with_name_line(tmp_path):
    f = tmp_path / "sat.tle"
    f.write_text("SSO-TEST\n" + "\n".join(TLES["sso"]) + "\n")
    assert tool(f).stdout == tool(*TLES["sso"]).stdout
    f.write_text(TLES["sso"][0] + "\n")
    p = tool(f)
    assert p.returncode == 1 and "expected a TLE" in p.stderr


def test_shipped_scenario_carries_the_tools_output():
    """sim/scenarios/tle_sso.scn: its fw.orbit.* lines are what the tool makes of its TLE."""
    text = (ROOT / "sim" / "scenarios" / "tle_sso.scn").read_text()
    tle_line = next(ln for ln in text.splitlines() if ln.startswith("orbit.tle"))
    l1, l2 = (s.strip() for s in tle_line.split("=", 1)[1].split("|"))
    want = tool(l1, l2).stdout.splitlines()
    got = [ln.strip() for ln in text.splitlines() if ln.startswith("fw.orbit.")]
    assert got == [w.strip() for w in want]


@pytest.mark.skipif(not SIL1.exists(), reason=f"not built: {SIL1}")
def test_ground_command_accepted_then_absurd_sets_refused(tmp_path):
    """The tool's command at 1 s is taken (one swap, the new elements active); at 2, 3 and 4 s
    absurd sets are refused as a whole and counted, and the elements stay the tool's."""
    good = tool(*TLES["sso"], "--format", "sil", "--at-s", 1).stdout.split()
    assert good[0] == "--command-params"
    bad = ["2:orbit.sma_m=6.0e6,orbit.ecc=0.95",            # below the Earth, e out of range
           "3:orbit.sma_m=7.0e6,orbit.ecc=0.5",             # in range, perigee 3500 km
           "4:orbit.inc_deg=45,orbit.ecc=0.95"]             # one good value, one absurd
    stats = tmp_path / "fw.json"
    cmd = [str(SIL1), "--scenario", ROOT / "sim" / "scenarios" / "default.scn", "--out", tmp_path,
           "--no-sim-log", "--duration-s", 5, "--fw-stats", stats, *good]
    for b in bad:
        cmd += ["--command-params", b]
    p = subprocess.run(list(map(str, cmd)), capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    s = json.loads(stats.read_text())
    assert s["param_swaps"] == 1 and s["param_rejects"] == 3
    answers = s["param_commands"]
    assert [c["sent"] for c in answers] == [1, 1, 1, 1]
    assert answers[0]["status"] == 0 and all(c["status"] != 0 for c in answers[1:])
    assert answers[1]["refused"] == "orbit.sma_m"  # the first out-of-range value
    assert answers[2]["refused"] == "orbit.ecc"    # the perigee cross-check
    assert answers[3]["refused"] == "orbit.ecc"
    sent = dict(kv.split("=") for kv in good[1].split(":", 1)[1].split(","))
    for k, v in sent.items():
        assert s["orbit"][k.split(".", 1)[1]] == pytest.approx(np.float32(float(v)), rel=1e-7), k
    assert s["orbit"]["inc_deg"] == pytest.approx(97.6, rel=1e-7)  # not 45: all or nothing


@pytest.mark.skipif(not SIL1.exists(), reason=f"not built: {SIL1}")
@pytest.mark.parametrize("spec,msg", [("x:orbit.ecc=0", "wants T:NAME=VALUE"),
                                      ("1:orbit.ecc", "wants NAME=VALUE pairs"),
                                      ("1:orbit.ecc=nan", "wants a number"),
                                      ("1:orbit.ecc=0.1,", "wants NAME=VALUE pairs")])
def test_ground_command_syntax(spec, msg):
    p = subprocess.run([str(SIL1), "--scenario", str(ROOT / "sim" / "scenarios" / "default.scn"),
                        "--command-params", spec], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and msg in p.stderr, p.stderr


def test_epoch_moved_is_the_same_on_board_orbit():
    """--epoch-jd a day and a bit later: the on-board model from those elements is, at its
    epoch, where the model from the TLE-epoch elements is then (the same orbit re-epoched)."""
    l1, l2 = TLES["iss"]
    v0 = scn_values(tool(l1, l2).stdout)
    jd0 = v0["epoch_jd_day"] + v0["epoch_jd_frac"] - 0.5 / 86400
    v1 = scn_values(tool(l1, l2, "--epoch-jd", jd0 + 1.25, "--epoch-t-s", 3600).stdout)
    jd1 = v1["epoch_jd_day"] + v1["epoch_jd_frac"] - 0.5 / 86400
    assert (jd1 - jd0) * 86400.0 == pytest.approx(1.25 * 86400.0, abs=1e-3)
    assert v1["epoch_t_s"] == 3600
    d = np.linalg.norm(kepler_j2_secular(v1, 0.0) - kepler_j2_secular(v0, (jd1 - jd0) * 86400.0))
    assert d < 5.0  # metres: 9 printed digits of the angles (1e-6 deg ~ 0.1 m)
