"""SIL harness end to end with the TEST-ONLY stand-in plant and firmware (tests/e2e): the
lockstep protocol, retries, determinism, logs, failure handling.  Every multi-process run is
inside a private network namespace (sil_run.py's default, or in_netns)."""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "e2e"))
import silutil as su  # noqa: E402

pytestmark = pytest.mark.skipif(not su.standin_bin("adcs_sil1").exists(),
                                reason="stand-in SIL binaries not built (make _sil-standin)")


def run_ok(out, *args):
    r = su.sil_run("--standin", "--out", out, "--no-plots", *args, su.STANDIN_SCN)
    assert r.returncode == 0, r.stderr
    return r


def test_lockstep_log_has_each_cycle_once_in_order(tmp_path):
    run_ok(tmp_path, "--duration-s", 20)
    ev = su.read_log(tmp_path / "sil_sim.lcmlog")
    samples = [(t, m) for t, ch, m in ev if ch == "ADCS_SENSORS"]
    answers = [(t, m) for t, ch, m in ev if ch == "ADCS_CYCLE"]
    assert [m.seq for _, m in samples] == list(range(200))
    assert [m.seq for _, m in answers] == list(range(200))
    # The firmware's only clock is the plant's: t_us = seq * 0.1 s exactly, log stamped with it.
    assert all(m.t_us == 100000 * m.seq and t == m.t_us for t, m in samples)
    # Lockstep order: every answer directly follows its sample.
    order = [(ch, m.seq) for _, ch, m in ev if ch in ("ADCS_SENSORS", "ADCS_CYCLE")]
    assert order == [(ch, k) for k in range(200) for ch in ("ADCS_SENSORS", "ADCS_CYCLE")]
    st = su.stats(tmp_path)
    assert st["cycles"] == 200 and st["plant_steps"] == 2000 and st["status"] == 0
    assert st["sim_time_s"] == pytest.approx(20.0)


def test_live_log_holds_the_same_messages_best_effort(tmp_path):
    """lcm-logger's wall-clock log: what it caught are the sim-time log's sample and answer
    payloads, in order.  It is best effort (UDP, and lcm-logger's subscription queue drops
    when the logger is starved of CPU), so only most of them are required."""
    run_ok(tmp_path, "--duration-s", 5, "--live-log")
    sim = [(ch, m.encode()) for _, ch, m in su.read_log(tmp_path / "sil_sim.lcmlog")
           if ch in ("ADCS_SENSORS", "ADCS_CYCLE")]
    live = [(ch, m) for _, ch, m in su.read_log(tmp_path / "sil_live.lcmlog")
            if ch in ("ADCS_SENSORS", "ADCS_CYCLE")]
    # The wire carries the run's random identifier; the sim log writes 0 in its place.
    run_id = su.stats(tmp_path)["run_id"]
    assert run_id != 0 and all(m.run_id == run_id for _, m in live)
    for _, m in live:
        m.run_id = 0
    live = [(ch, m.encode()) for ch, m in live]
    # End-of-run samples, re-published samples and repeated answers are on the bus only.
    live = [x for x in live if not (x[0] == "ADCS_SENSORS" and _is_end(x[1]))]
    seen, first = set(), []
    for x in live:
        if x not in seen:
            seen.add(x)
            first.append(x)
    pos = {x: i for i, x in enumerate(sim)}
    idx = [pos[x] for x in first]  # KeyError: a live message the plant never exchanged
    assert idx == sorted(idx)
    assert len(first) >= 0.5 * len(sim)
    s = su.summary(tmp_path)
    assert s["live_log_coverage"] == pytest.approx(
        sum(1 for ch, _ in first if ch == "ADCS_SENSORS") / 50, abs=0.05)


def _is_end(raw):
    import adcs
    return adcs.sensor_sample_t.decode(raw).flags & adcs.sensor_sample_t.FLAG_END


def test_same_seed_byte_identical_across_runs_and_transports(tmp_path):
    a, b, c, d = (tmp_path / x for x in "abcd")
    run_ok(a, "--duration-s", 30, "--seed", 7)
    run_ok(b, "--duration-s", 30, "--seed", 7)
    run_ok(c, "--duration-s", 30, "--seed", 7, "--single-process")
    run_ok(d, "--duration-s", 30, "--seed", 8, "--single-process")
    for name in ("sil.csv", "sil_sim.lcmlog"):
        ref = (a / name).read_bytes()
        assert (b / name).read_bytes() == ref, f"{name}: two runs differ"
        assert (c / name).read_bytes() == ref, f"{name}: udpm vs memq differ"
        assert (d / name).read_bytes() != ref, f"{name}: the seed has no effect"


def test_withheld_answers_are_retried_and_change_nothing(tmp_path):
    """Answers lost on the way (fault injection in the firmware link) are recovered by the
    plant's re-publish; the firmware answers the repeat from its cache, so the run is
    byte-identical to an undisturbed one."""
    ref, lossy = tmp_path / "ref", tmp_path / "lossy"
    run_ok(ref, "--duration-s", 3, "--seed", 3)
    r = run_ok(lossy, "--duration-s", 3, "--seed", 3, "--fw-arg=--drop-every", "--fw-arg=7",
               "--fw-arg=--dup-every", "--fw-arg=5")
    st = su.stats(lossy)
    n_dropped = len(range(0, 30, 7))
    assert st["republish"] >= n_dropped
    assert st["duplicate_answers"] >= len([k for k in range(0, 30, 5) if k % 7])
    assert f"{n_dropped} answers withheld" in r.stderr
    assert (lossy / "sil.csv").read_bytes() == (ref / "sil.csv").read_bytes()
    # The sim-time log too, except the telemetry, which rightly counts the repeats.
    def msgs(d):
        return [(t, ch, m.encode()) for t, ch, m in su.read_log(d / "sil_sim.lcmlog")
                if ch != "ADCS_TLM"]
    assert msgs(lossy) == msgs(ref)
    tlm = [m for _, ch, m in su.read_log(lossy / "sil_sim.lcmlog") if ch == "ADCS_TLM"]
    assert tlm[-1].n_repeat >= len([k for k in range(0, 30, 7) if k < tlm[-1].seq]) > 0


def test_hung_firmware_fails_the_run_with_a_message(tmp_path):
    r = su.sil_run("--standin", "--out", tmp_path, "--no-plots", "--duration-s", 60,
                   "--timeout-s", 1, su.STANDIN_SCN, timeout=60)
    assert r.returncode == 0, r.stderr  # sanity: the same run without the hang passes
    import os
    env = dict(os.environ, ADCS_STANDIN_FW_HANG_AT="123")
    cmd = [su.PY, str(su.RUNNER), "--build", str(su.BUILD), "--quiet", "--standin", "--out",
           str(tmp_path), "--no-plots", "--duration-s", "60", "--timeout-s", "1",
           str(su.STANDIN_SCN)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, env=env)
    assert r.returncode == 3, r.stderr
    assert "no answer from the firmware for seq 123" in r.stderr
    assert "run FAILED" in r.stderr
    # What was logged so far is kept.
    csv = su.summary(tmp_path)
    assert csv["status"] == "failed" and csv["cycles"] == 123
    rows = (tmp_path / "sil.csv").read_text().splitlines()
    assert len(rows) == 1 + 13  # header + one row per 10 cycles for seq 0..120


def test_killed_firmware_process_stops_the_plant(tmp_path):
    """SIGKILL the firmware process mid-run: the plant must end with its timeout error
    (exit 3) instead of waiting forever; the subprocess timeout turns a hang into a failure."""
    plant, fw = su.standin_bin("adcs_plant"), su.standin_bin("adcs_fw")
    script = (f"{fw} & FW=$!; "
              f"{plant} --scenario {su.STANDIN_SCN} --out {tmp_path} --duration-s 1e6 "
              f"--timeout-s 1 & PL=$!; "
              f"while [ ! -s {tmp_path}/sil.csv ]; do sleep 0.05; done; sleep 0.3; "
              f"kill -9 $FW; wait $PL; echo PLANT_RC=$?")
    r = su.in_netns(script, timeout=60)
    assert "PLANT_RC=3" in r.stdout, r.stdout + r.stderr
    assert "no answer from the firmware" in r.stderr
    st = su.stats(tmp_path)
    assert st["status"] == 3 and st["cycles"] > 0
    assert (tmp_path / "sil.csv").stat().st_size > 0


def test_firmware_exits_when_the_plant_disappears(tmp_path):
    plant, fw = su.standin_bin("adcs_plant"), su.standin_bin("adcs_fw")
    script = (f"{fw} --silence-s 1 & FW=$!; "
              f"{plant} --scenario {su.STANDIN_SCN} --out {tmp_path} --duration-s 1e6 & PL=$!; "
              f"while [ ! -s {tmp_path}/sil.csv ]; do sleep 0.05; done; "
              f"kill -9 $PL; wait $FW; echo FW_RC=$?")
    r = su.in_netns(script, timeout=60)
    assert "FW_RC=3" in r.stdout, r.stdout + r.stderr
    assert "the plant stopped" in r.stderr


def test_bad_scenario_name_and_file(tmp_path):
    r = su.sil_run("--standin", "--out", tmp_path, "no_such_scenario")
    assert r.returncode == 2 and "unknown scenario 'no_such_scenario'" in r.stderr
    r = su.sil_run("--standin", "--out", tmp_path, tmp_path / "missing.scn")
    assert r.returncode == 2 and "scenario file not found" in r.stderr


def test_bad_options_are_rejected():
    for args in (["--duration-s", "-3"], ["--seed", "x1"], ["--csv-every", "0"], ["--bogus"]):
        r = subprocess.run([str(su.standin_bin("adcs_sil1")), "--scenario",
                            str(su.STANDIN_SCN), *args], capture_output=True, text=True)
        assert r.returncode == 2, (args, r.stderr)
        assert r.stderr.strip()
    r = subprocess.run([str(su.standin_bin("adcs_fw")), "--tlm-every", "-1"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "--tlm-every" in r.stderr


def test_bdot_standin_reduces_rate_and_summary_fields(tmp_path):
    """Harness arithmetic against the CSV it wrote: summary figures recomputed here."""
    run_ok(tmp_path, "--duration-s", 600, "--single-process")
    s = su.summary(tmp_path)
    for key in ("scenario", "seed", "transport", "sim_time_s", "wall_time_s",
                "real_time_factor", "detumble_time_s", "final_attitude_error_deg",
                "max_attitude_error_last_orbit_deg", "final_rate_deg_s", "max_abs_pwm",
                "max_abs_voltage_V", "mode_transitions"):
        assert key in s
    data = np.genfromtxt(tmp_path / "sil.csv", delimiter=",", names=True)
    w = np.sqrt(data["omega_BO_x_rad_s"] ** 2 + data["omega_BO_y_rad_s"] ** 2 +
                data["omega_BO_z_rad_s"] ** 2)
    assert s["final_rate_deg_s"] == pytest.approx(math.degrees(w[-1]), rel=1e-6)
    assert w[-1] < w[0]  # B-dot took energy out
    assert s["max_abs_pwm"] >= np.abs(data["fw_pwm_x"]).max()
    assert s["transport"] == "memq" and s["seed"] == 1


def test_sim_log_replays_with_lcm_logplayer(tmp_path):
    """The sim-time log is a standard LCM log: lcm-logplayer publishes it, lcm-logger records
    the replay, and the replayed messages are the logged ones, in order."""
    run_ok(tmp_path, "--duration-s", 3, "--single-process")
    import lcm
    bindir = Path(lcm.__file__).resolve().parent.parent / "bin"
    src, dst = tmp_path / "sil_sim.lcmlog", tmp_path / "replay.lcmlog"
    want = [(ch, m.encode() if hasattr(m, "encode") else m) for _, ch, m in su.read_log(src)]
    last = want[-1][0]
    n_last = sum(1 for ch, _ in want if ch == last)
    wait = f"{su.PY} {su.ROOT / 'tests/e2e/lcm_wait.py'}"
    # Conditions, not sleeps: the logger records (probe) before the replay starts, and holds
    # every event of the last channel before it is stopped.
    script = (f"export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'; "
              f"{bindir / 'lcm-logger'} -q -f {dst} & LG=$!; {wait} ready {dst} && "
              f"{bindir / 'lcm-logplayer'} -s 100 {src} && {wait} count {dst} {last} {n_last}; "
              f"kill -TERM $LG; wait $LG")
    r = su.in_netns(script, timeout=120)
    assert dst.exists(), r.stderr
    got = [(ch, m.encode() if hasattr(m, "encode") else m) for _, ch, m in su.read_log(dst)
           if ch != "ADCS_TEST_PROBE"]
    # The replay crosses UDP to a third process: on a loaded machine the kernel may drop a
    # datagram to the logger (the C lcm-logger lost 6 of 168 frames in a loaded CI run of
    # test_can_lcm_sil).  Every replayed message must be the logged one, in order (a
    # subsequence), and at most 10 % may be missing.
    it = iter(want)
    assert all(any(g == w for w in it) for g in got), "replayed messages differ or are reordered"
    assert len(want) - len(got) <= max(1, len(want) // 10), (len(got), len(want))
