"""SIL end to end with the real plant (sim/plant) and the real firmware (firmware/app):
every scenario of sim/scenarios, two processes in lockstep over LCM inside a private network
namespace (sil_run.py's default); the long `default` acceptance run in single-process mode.
Truth comes from the scenario text (parsed here, independently of sim/scenario/scenario.c) and
from physics (B-dot removes rotational energy)."""
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "e2e"))
import silutil as su  # noqa: E402

SCN_DIR = su.ROOT / "sim" / "scenarios"
SCENARIOS = sorted(p.stem for p in SCN_DIR.glob("*.scn"))
HAVE_REAL = su.real_bin("adcs_plant").exists() and su.real_bin("adcs_fw").exists()
pytestmark = pytest.mark.skipif(not HAVE_REAL, reason="real SIL binaries not built "
                                "(needs sim/plant and firmware/app; make _sil-bins)")

UNIT = {"rad": 1.0, "deg": math.pi / 180, "1/s": 1.0, "rad/s": 1.0, "deg/s": math.pi / 180,
        "N*m*s": 1.0, "kg*m^2": 1.0}


def scn_value(name, key):
    """A vector key of a scenario file, in SI, parsed from the text (None if absent)."""
    for line in (SCN_DIR / f"{name}.scn").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        m = re.match(rf"{re.escape(key)}\s*=\s*(.+)$", line)
        if m:
            *nums, unit = m.group(1).split()
            return np.array([float(x) for x in nums]) * UNIT[unit]
    return None


def csv(out):
    return np.genfromtxt(Path(out) / "sil.csv", delimiter=",", names=True)


@pytest.fixture(scope="module")
def short_runs(tmp_path_factory):
    """Every scenario for 120 s, two processes in a namespace: {name: (returncode, out, stderr)}."""
    res = {}
    for name in SCENARIOS:
        out = tmp_path_factory.mktemp(name)
        r = su.sil_run("--out", out, "--duration-s", 120, "--no-plots", name, timeout=600)
        res[name] = (r.returncode, out, r.stderr)
    return res


KNOWN_BAD = {}  # name -> reason, for a scenario that is known not to run yet


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.xfail(
    strict=True, reason=KNOWN_BAD[n])) if n in KNOWN_BAD else n for n in SCENARIOS])
def test_scenario_runs_two_process_and_starts_where_the_file_says(short_runs, name):
    rc, out, err = short_runs[name]
    assert rc == 0, err
    s = su.summary(out)
    assert s["transport"] == "udpm-netns" and s["status"] == "ok"
    assert s["sim_time_s"] == pytest.approx(120.0) and s["cycles"] == 1200
    d = csv(out)
    assert len(d) == 120  # one row per second
    e0 = scn_value(name, "init.euler_yzx")
    if e0 is not None:
        got = np.array([d["alpha_rad"][0], d["beta_rad"][0], d["gamma_rad"][0]])
        assert got == pytest.approx(e0, rel=1e-8, abs=1e-12)
    for key, col in (("init.omega_BO", "omega_BO"), ("init.omega_BN", "omega_BN")):
        w0 = scn_value(name, key)
        if w0 is not None:
            got = np.array([d[f"{col}_{c}_rad_s"][0] for c in "xyz"])
            assert got == pytest.approx(w0, rel=1e-8, abs=1e-15)
    h0 = scn_value(name, "init.wheel_momentum")
    if h0 is not None:
        got = np.array([d[f"h_wheel_{c}_Nms"][0] for c in "xyz"])
        assert got == pytest.approx(h0, rel=1e-8, abs=1e-12)


def _bdot_energy_check(tmp_path, scenario):
    r = su.sil_run("--out", tmp_path, "--duration-s", 900, "--no-plots", scenario, timeout=600)
    assert r.returncode == 0, r.stderr
    d = csv(tmp_path)
    mode = d["fw_mode"]
    i_det = int(np.argmax(mode == 1))
    assert mode[i_det] == 1, "the firmware never entered DETUMBLE"
    assert np.all(mode[i_det:] == 1)
    # Body rotational energy 1/2 w.J.w (J from the scenario file), sampled in DETUMBLE.
    j = scn_value("default", "body.inertia")
    w = np.stack([d[f"omega_BN_{c}_rad_s"] for c in "xyz"], axis=1)
    e = 0.5 * (w ** 2 * j).sum(axis=1)
    assert e[-1] < 0.85 * e[i_det], (e[i_det], e[-1])
    rate = d["rate_BO_deg_s"]
    assert rate[-1] < rate[i_det] - 0.1


def test_default_bdot_removes_rotational_energy(tmp_path):
    _bdot_energy_check(tmp_path, "default")


def test_real_run_byte_identical_across_transports_and_seed_matters(tmp_path):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    for out, extra in ((a, []), (b, ["--single-process"]), (c, ["--single-process", "--seed", 2])):
        r = su.sil_run("--out", out, "--duration-s", 60, "--no-plots", "--no-live-log",
                       *extra, "default")
        assert r.returncode == 0, r.stderr
    for name in ("sil.csv", "sil_sim.lcmlog"):
        assert (b / name).read_bytes() == (a / name).read_bytes(), name
        assert (c / name).read_bytes() != (a / name).read_bytes(), name


@pytest.mark.parametrize("line,expect", [
    ("fw.magctrl.k_s = 99 N*m", "fw.magctrl.k_s = 99 N*m: refused by the firmware"),
    ("fw.magctrl.k_s = 0.001 N*m*s", "unit 'N*m' expected, got 'N*m*s'"),
    ("fw.no.such.param = 1 -", "fw.no.such.param: no such firmware parameter"),
])
def test_bad_firmware_parameter_fails_with_file_and_line(tmp_path, line, expect):
    scn = tmp_path / "bad.scn"
    scn.write_text(f"include = {SCN_DIR / 'default.scn'}\n{line}\n")
    r = su.sil_run("--out", tmp_path / "o", "--duration-s", 1, "--no-plots", scn)
    assert r.returncode == 2, r.stderr
    assert f"{scn}:2:" in r.stderr and expect in r.stderr
    assert "scenario rejected" in r.stderr


@pytest.fixture(scope="module")
def default_full(tmp_path_factory):
    """The whole `default` scenario (4 orbits), single process, with the gains it ships."""
    out = tmp_path_factory.mktemp("default_full")
    r = su.sil_run("--out", out, "--single-process", "default", timeout=900)
    assert r.returncode == 0, r.stderr
    return out


def test_default_full_run_detumbles_within_1_5_orbits(default_full):
    s = su.summary(default_full)
    # run.duration = 4 orbit counts the two-body period of the osculating a (5730.1 s); the
    # Cowell truth's nodal period, which the summary counts by u, is 0.07 % shorter (mean a
    # 9.5 km below the osculating one, and J2's u rate n (1 - k) at i = 90 deg): 4.0027 orbits
    assert s["orbits"] == pytest.approx(4.0027, abs=1e-3)
    assert s["detumble_time_s"] is not None
    assert s["detumble_time_s"] <= 1.5 * s["orbit_period_s"]
    assert [m["to"] for m in s["mode_transitions"]][:2] == ["DETUMBLE", "STABILIZE"]
    assert s["final_rate_deg_s"] < s["detumble_threshold_deg_s"]
    for png in ("attitude_vs_u.png", "wheels.png", "modes.png", "actuators.png"):
        assert (default_full / png).stat().st_size > 10000


def test_default_full_run_ends_below_7_5_deg(default_full):
    # With the Cowell truth the law holds 2-9 deg per orbit over 50 orbits (worst 8.7 deg,
    # tools/adcs_harness/run/per_orbit_error.py); the 4-orbit run ends at 6.5 deg (3.8 with the old two-body
    # truth, where the firmware's J2 model and the truth disagreed and the error then grew
    # to 40 deg by orbit 49).  The on-board orbit's share is small: its frame is within
    # 0.05 deg of the truth's O over the run (tools/orbit_error).
    assert su.summary(default_full)["final_attitude_error_deg"] < 7.5


def test_can_path_frames_ride_the_lockstep_and_stay_deterministic(tmp_path):
    """--can: the firmware commands coils and wheels only through CAN frames to the TCU model.
    Every answer announces its frames (n_can_frames) and the sim-time log holds exactly
    those frames between the sample and the answer; udpm and memq give the same bytes."""
    a, b = tmp_path / "a", tmp_path / "b"
    for out, extra in ((a, []), (b, ["--single-process"])):
        r = su.sil_run("--can", "--out", out, "--duration-s", 30, "--no-plots", "--no-live-log",
                       *extra, "default")
        assert r.returncode == 0, r.stderr
    for name in ("sil.csv", "sil_sim.lcmlog"):
        assert (b / name).read_bytes() == (a / name).read_bytes(), name
    import adcs
    ev = su.read_log(a / "sil_sim.lcmlog")
    n_fw, n_tcu, checked = 0, 0, 0
    for t, ch, m in ev:
        if ch == "ADCS_SENSORS":
            n_fw = 0
        elif ch == "CAN_TCU":
            f = adcs.can_frame_t.decode(m)
            if f.sender == adcs.can_frame_t.SENDER_ADCS:
                n_fw += 1
                assert f.t_us == t  # stamped with the cycle's simulated time
            else:
                n_tcu += 1
        elif ch == "ADCS_CYCLE":
            assert m.n_can_frames == n_fw, (m.seq, m.n_can_frames, n_fw)
            checked += m.n_can_frames > 0
    assert checked > 100 and n_tcu > 100


def test_can_run_with_a_late_firmware_matches_the_single_process_run(tmp_path):
    """The firmware process starts 0.3 s after the plant (the plant re-publishes sample 0
    until it answers): the TCU's frames of that race must not change the run, so the
    two-process sim log and CSV equal the single-process ones byte for byte."""
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    scn = su.ROOT / "sim" / "scenarios" / "default.scn"
    r = su.in_netns(f"{su.real_bin('adcs_plant')} --scenario {scn} --out {a} --duration-s 30 "
                    f"--can & sleep 0.3; {su.real_bin('adcs_fw')} --scenario {scn} --can; wait")
    assert r.returncode == 0, r.stderr
    assert re.search(r"[1-9]\d* re-publishes", r.stderr), r.stderr  # the race did happen
    r = subprocess.run([str(su.real_bin("adcs_sil1")), "--scenario", str(scn), "--out", str(b),
                        "--duration-s", "30", "--can"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert (a / "sil.csv").read_bytes() == (b / "sil.csv").read_bytes()
    # The sim log too, byte for byte, but for the telemetry's n_repeat: when the firmware
    # subscribes in the middle of the re-publishes it may get sample 0 twice and answer the
    # second from its cache, and n_repeat honestly counts that (seen 2 in 25 loaded runs).
    def events(d):
        out = []
        for t, ch, m in su.read_log(d / "sil_sim.lcmlog"):
            if ch == "ADCS_TLM":
                m.n_repeat = 0
            out.append((t, ch, m if isinstance(m, bytes) else m.encode()))
        return out
    assert events(a) == events(b)


def test_truth_attitude_reaches_the_firmware(tmp_path):
    """--truth-attitude: the sample carries the plant's q_BO with ADCS_IN_ATT_EXT and the
    firmware reports it as its attitude (the estimator bypassed)."""
    r = su.sil_run("--truth-attitude", "--out", tmp_path, "--duration-s", 60, "--no-plots",
                   "--no-live-log", "default")
    assert r.returncode == 0, r.stderr
    import adcs
    samples = [m for _, ch, m in su.read_log(tmp_path / "sil_sim.lcmlog") if ch == "ADCS_SENSORS"]
    assert all(m.valid & (1 << 5) for m in samples)
    d = csv(tmp_path)
    q_true = np.stack([d[f"q_BO_{c}"] for c in "wxyz"], axis=1)
    q_fw = np.stack([d[f"fw_q_BO_{c}"] for c in "wxyz"], axis=1)
    ok = d["fw_att_valid"] == 1
    assert ok[20:].all()
    # Same rotation to float precision (acos near 1 would magnify the float rounding).
    diff = np.minimum(np.linalg.norm(q_true - q_fw, axis=1), np.linalg.norm(q_true + q_fw, axis=1))
    assert diff[ok].max() < 1e-6


def test_default_full_run_through_can_detumbles_within_1_5_orbits(tmp_path):
    """The same acceptance run with the coils commanded only through CAN frames to the TCU
    model (--can), single process."""
    r = su.sil_run("--can", "--out", tmp_path, "--single-process", "--no-plots", "default",
                   timeout=900)
    assert r.returncode == 0, r.stderr
    s = su.summary(tmp_path)
    assert s["transport"] == "memq+can"
    assert s["detumble_time_s"] is not None
    assert s["detumble_time_s"] <= 1.5 * s["orbit_period_s"]
    assert [m["to"] for m in s["mode_transitions"]][:2] == ["DETUMBLE", "STABILIZE"]


def test_sim_log_every_keeps_every_nth_exchange_and_all_else(tmp_path):
    """--sim-log-every 10 (make sil's default): the sample, CAN frames and answer of every
    10th cycle, and every telemetry, event and truth message of the full record; the CSV
    and the run itself are untouched."""
    full, thin = tmp_path / "full", tmp_path / "thin"
    for out, extra in ((full, []), (thin, ["--sim-log-every", "10"])):
        r = su.sil_run("--can", "--single-process", "--out", out, "--duration-s", 30,
                       "--no-plots", *extra, "default")
        assert r.returncode == 0, r.stderr
    assert (thin / "sil.csv").read_bytes() == (full / "sil.csv").read_bytes()
    ev_full, ev_thin = su.read_log(full / "sil_sim.lcmlog"), su.read_log(thin / "sil_sim.lcmlog")
    exchange = ("ADCS_SENSORS", "ADCS_CYCLE", "CAN_TCU")
    cycle_of = {}  # t_us -> seq of the exchange, from the full log's samples
    for t, ch, m in ev_full:
        if ch == "ADCS_SENSORS":
            cycle_of[t] = m.seq
    def raw(m):
        return m if isinstance(m, bytes) else m.encode()
    want = [(t, ch, raw(m)) for t, ch, m in ev_full
            if ch not in exchange or cycle_of.get(t, -1) % 10 == 0]
    got = [(t, ch, raw(m)) for t, ch, m in ev_thin]
    assert got == want
    seqs = [m.seq for _, ch, m in ev_thin if ch == "ADCS_SENSORS"]
    assert seqs == list(range(0, 300, 10))
    assert sum(ch == "CAN_TCU" for _, ch, _ in ev_thin) > 50
    assert (thin / "sil_sim.lcmlog").stat().st_size < 0.3 * (full / "sil_sim.lcmlog").stat().st_size
