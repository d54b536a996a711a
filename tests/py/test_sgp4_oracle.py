"""The plant's SGP4 (sim/plant/sgp4.c, through build/host/tools/sgp4_print) against the
python sgp4 package (Vallado's own code, an implementation the plant's was not derived from):
position and velocity in TEME from the epoch to one day after, for a set of TLEs of
different kinds; and refused TLEs (one clear error line, nonzero exit, no output)."""
import subprocess

import numpy as np
import pytest
from sgp4.api import WGS72, Satrec

from conftest import BUILD

PRINT = BUILD / "host" / "tools" / "sgp4_print"
pytestmark = pytest.mark.skipif(not PRINT.exists(), reason=f"not built: {PRINT}")

# name: (line 1, line 2).  00005 and 06251 are from Vallado's verification set (SGP4-VER.TLE:
# an eccentric orbit and a low one with strong drag); 25544 an ISS element set; 99001 an
# invented sun-synchronous one like the default mission (550 km, i = 97.6 deg).
TLES = {
    "00005_eccentric": (
        "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753",
        "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667"),
    "06251_drag": (
        "1 06251U 62025E   06176.82412014  .00008885  00000-0  12808-3 0  3985",
        "2 06251  58.0579  54.0425 0030035 139.1568 221.1854 15.56387291  6774"),
    "25544_iss": (
        "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927",
        "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537"),
    "99001_sso": (
        "1 99001U 26001A   26001.50000000  .00000500  00000-0  25000-4 0  9998",
        "2 99001  97.6000  45.0000 0012000  90.0000 270.1000 15.05000000    16"),
}
TIMES_MIN = np.linspace(0.0, 1440.0, 97)  # every 15 min over a day


def run_print(l1, l2, times=()):
    return subprocess.run([str(PRINT), l1, l2, *[repr(float(t)) for t in times]],
                          capture_output=True, text=True, timeout=30)


@pytest.mark.parametrize("name", sorted(TLES))
def test_agrees_with_python_sgp4(name):
    l1, l2 = TLES[name]
    p = run_print(l1, l2, TIMES_MIN)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    got_epoch = float(lines[0].split()[1])
    ours = np.array([[float(x) for x in ln.split()] for ln in lines[1:]])
    sat = Satrec.twoline2rv(l1, l2, WGS72)
    assert abs(got_epoch - (sat.jdsatepoch + sat.jdsatepochF)) * 86400.0 < 1e-3
    ref = []
    for t in TIMES_MIN:
        err, r, v = sat.sgp4_tsince(float(t))
        assert err == 0
        ref.append([t, *(1e3 * np.array(r)), *(1e3 * np.array(v))])
    ref = np.array(ref)
    dr = np.linalg.norm(ours[:, 1:4] - ref[:, 1:4], axis=1)
    dv = np.linalg.norm(ours[:, 4:7] - ref[:, 4:7], axis=1)
    print(f"{name}: epoch |dr| {dr[0]:.3g} m |dv| {dv[0]:.3g} m/s; "
          f"1 day max |dr| {dr.max():.3g} m max |dv| {dv.max():.3g} m/s")
    assert dr[0] <= 1.0 and dr.max() <= 1.0
    assert dv[0] <= 1e-3 and dv.max() <= 1e-3


def corrupt(line, col, ch):
    return line[:col - 1] + ch + line[col:]


def with_checksum(s):
    """The line with column 69 recomputed (digits count their value, '-' one, others 0)."""
    return s[:68] + str(sum(int(c) if c.isdigit() else c == "-" for c in s[:68]) % 10)


ISS = TLES["25544_iss"]


@pytest.mark.parametrize("l1,l2,why", [
    (corrupt(ISS[0], 69, "8"), ISS[1], "line 1: bad checksum"),
    (ISS[0], corrupt(ISS[1], 69, "0"), "line 2: bad checksum"),
    (ISS[0][:60], ISS[1], "line 1: bad length"),
    (ISS[0], ISS[1][:68], "line 2: bad length"),
    (ISS[0], "3" + ISS[1][1:], "line 2: bad line number"),
    # letters or a blank in numeric fields, the checksum made right again so that the field
    # check is what refuses them
    (ISS[0], with_checksum(corrupt(ISS[1], 12, "A")), "line 2: bad field"),
    (with_checksum(corrupt(ISS[0], 25, "x")), ISS[1], "line 1: bad field"),
    (ISS[0], with_checksum(corrupt(ISS[1], 30, "O")), "line 2: bad field"),  # eccentricity
    (with_checksum(corrupt(ISS[0], 59, "/")), ISS[1], "line 1: bad field"),  # bstar exponent
    (ISS[0], with_checksum(corrupt(ISS[1], 56, " ")), "line 2: bad field"),  # mean motion
    (with_checksum(corrupt(ISS[0], 7, "5")), ISS[1], "line 2: the two lines are of different"),
])
def test_refused(l1, l2, why):
    p = run_print(l1, l2, [0.0])
    assert p.returncode == 1
    assert p.stdout == ""
    assert why in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_deep_space_refused():
    # a 12-hour orbit (2 rev/day) needs SDP4
    l1 = "1 99002U 26001A   26001.50000000  .00000000  00000-0  00000-0 0  9990"
    l2 = "2 99002  63.4000  45.0000 7000000 270.0000  10.0000  2.00000000    1"
    p = run_print(with_checksum(l1), with_checksum(l2), [0.0])
    assert p.returncode == 1 and "deep-space" in p.stderr, p.stderr
