"""Issue 15: the lockstep authenticates its peer by the run identifier.

Inside one private network namespace: a forger answers every early sample with a forged
ADCS_CYCLE (right seq, 24 V, full PWM), publishes a forged next sample, and garbage on every
run channel; a second run shares the network with a first.  Each run must end not ok
(exit 6, run_stats.json says why, with the counts), and fly exactly what an undisturbed run
flies: its sil.csv is byte-identical to a single-process run's, its sim log holds only its
own run's messages (those of the single-process run: the log's run_id is always 0), and
its firmware ends on its own plant's end sample.  No timing assertions; every process is
bounded.
"""
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import BUILD, ROOT

NETNS = "ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo; "
SCN = ROOT / "sim/scenarios/default.scn"
DUR = "600"  # 6,000 cycles: seconds of wall time for the Python forger to be heard, even on a loaded machine
RUN_ID = 123456789

FORGER = r'''
import sys, time, lcm
sys.path.insert(0, sys.argv[1])
from adcs import sensor_sample_t, cycle_output_t
lc = lcm.LCM()
seen = set()
def on_sample(ch, data):
    try:
        s = sensor_sample_t.decode(data)
    except Exception:
        return
    if s.seq in seen or s.seq > 20 or s.flags:
        return
    seen.add(s.seq)
    a = cycle_output_t()            # forged answer: right seq, no/foreign run id
    a.seq = s.seq; a.run_id = s.run_id + 1; a.valid = 1; a.coil_enable = 1; a.wheel_enable = 1
    a.pwm_duty = [1.0, 1.0, 1.0]; a.wheel_voltage = [24.0, 24.0, 24.0]; a.coil_on_time_s = 0.08
    lc.publish("ADCS_CYCLE", a.encode())
    n = sensor_sample_t()          # forged next sample
    n.seq = s.seq + 1; n.t_us = s.t_us + 100000; n.run_id = 0; n.gyro_B = [3.0, -3.0, 3.0]
    lc.publish("ADCS_SENSORS", n.encode())
    for ch in ("ADCS_TLM", "ADCS_EVENT", "CAN_TCU", "ADCS_CYCLE", "ADCS_SENSORS"):
        lc.publish(ch, b"\x00garbage" + bytes([s.seq & 0xFF]) * 7)
lc.subscribe("ADCS_SENSORS", on_sample)
open(sys.argv[2], "w").write("ready\n")
t_end = time.monotonic() + 120
while time.monotonic() < t_end and len(seen) < 21:
    lc.handle_timeout(200)
'''


def _need(tmp_path):
    for b in ("adcs_plant", "adcs_fw", "adcs_sil1"):
        if not (BUILD / "host/sil" / b).exists():
            pytest.skip(f"build {b} first")
    if shutil.which("unshare") is None or subprocess.run(
            ["unshare", "-n", "true"], capture_output=True).returncode != 0:
        pytest.skip("cannot create a private network namespace (unshare -n) for LCM udpm")


def _netns(script, tmp_path, timeout=240):
    (tmp_path / "run.sh").write_text("set -u\n" + NETNS + script)
    return subprocess.run(["unshare", "-n", "bash", str(tmp_path / "run.sh")], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout)


def _reference(tmp_path, can):
    """An undisturbed single-process run (another run id: the outputs do not depend on it):
    its sil.csv bytes and sim log path."""
    out = tmp_path / ("ref_can" if can else "ref")
    out.mkdir()
    subprocess.run([str(BUILD / "host/sil/adcs_sil1"), "--scenario", str(SCN), "--duration-s",
                    DUR, "--out", str(out), "--run-id", "7", *(["--can"] if can else [])],
                   check=True, capture_output=True, timeout=120)
    return (out / "sil.csv").read_bytes(), out / "sil_sim.lcmlog"


def _types():
    sys.path.insert(0, str(BUILD / "gen/lcm/py"))
    import adcs
    return adcs


def _log_events(path):
    import lcm
    return [(ev.channel, ev.timestamp, ev.data) for ev in lcm.EventLog(str(path), "r")]


def _log_clean(path, ref_path):
    """The sim log holds exactly the undisturbed run's messages, run_id 0 in each (the log
    is the scenario's and seed's, not the run id's); the answers' n_rejected (the
    firmware's count of what it rejected) and the telemetry's n_repeat (re-published
    samples, which follow the machine's load) are the fields that may differ."""
    adcs = _types()
    got, want = _log_events(path), _log_events(ref_path)
    assert len(got) == len(want)
    for (ch, t, data), (ch0, t0, data0) in zip(got, want):
        assert (ch, t) == (ch0, t0)
        assert data[8:16] == bytes(8), (ch, t)
        if ch == "ADCS_CYCLE":
            a, b = adcs.cycle_output_t.decode(data), adcs.cycle_output_t.decode(data0)
            a.n_rejected = b.n_rejected = 0
            data, data0 = a.encode(), b.encode()
        elif ch == "ADCS_TLM":  # repeats follow the machine's load (re-publishes), honestly
            a, b = adcs.telemetry_t.decode(data), adcs.telemetry_t.decode(data0)
            a.n_repeat = b.n_repeat = 0
            data, data0 = a.encode(), b.encode()
        assert data == data0, (ch, t)


def test_run_id_is_the_first_field_of_every_logged_type():
    """sil_log_write zeroes bytes 8..15 of every message (after LCM's 8-byte fingerprint):
    that is run_id only while run_id is every type's first field."""
    adcs = _types()
    names = sorted(p.stem[len("adcs_"):] for p in (ROOT / "sim/lcmtypes").glob("adcs_*.lcm"))
    assert len(names) >= 6, names
    rid = 0x0123456789ABCDEF
    for name in names:
        m = getattr(adcs, name)()
        m.run_id = rid
        raw = m.encode()
        assert raw[8:16] == rid.to_bytes(8, "big"), name
        m.run_id = 0
        assert m.encode()[8:16] == bytes(8) and m.encode()[16:] == raw[16:], name


@pytest.mark.parametrize("can", [False, True])
def test_sim_log_does_not_depend_on_the_run_id(tmp_path, can):
    exe = BUILD / "host/sil/adcs_sil1"
    if not exe.exists():
        pytest.skip("build adcs_sil1 first")
    outs = []
    for rid in ("0", "987654321"):
        out = tmp_path / rid
        out.mkdir()
        subprocess.run([str(exe), "--scenario", str(SCN), "--duration-s", "20", "--out",
                        str(out), "--run-id", rid, *(["--can"] if can else [])],
                       check=True, capture_output=True, timeout=120)
        assert json.loads((out / "run_stats.json").read_text())["run_id"] == int(rid)
        outs.append(out)
    for f in ("sil_sim.lcmlog", "sil.csv"):
        assert (outs[0] / f).read_bytes() == (outs[1] / f).read_bytes(), f
    chans = {ch for ch, _, _ in _log_events(outs[1] / "sil_sim.lcmlog")}
    assert {"ADCS_SENSORS", "ADCS_CYCLE", "ADCS_TRUTH", "ADCS_TLM"} <= chans, chans
    assert ("CAN_TCU" in chans) == can


def _plant(out, run_id, can):
    return (f"{BUILD}/host/sil/adcs_plant --scenario {SCN} --duration-s {DUR} --out {out} "
            f"--run-id {run_id} --timeout-s 30 {'--can' if can else ''}")


def _fw(run_id, can):
    return (f"timeout 200 {BUILD}/host/sil/adcs_fw --scenario {SCN} --run-id {run_id} "
            f"--silence-s 5 {'--can' if can else ''}")


@pytest.mark.parametrize("can", [False, True])
def test_forged_answer_sample_and_garbage_rejected(tmp_path, can):
    _need(tmp_path)
    ref, ref_log = _reference(tmp_path, can)
    out = tmp_path / "run"
    out.mkdir()
    (tmp_path / "forger.py").write_text(FORGER)
    r = _netns(f"""
{sys.executable} {tmp_path}/forger.py {BUILD}/gen/lcm/py {tmp_path}/ready &
F=$!
for i in $(seq 200); do [ -s {tmp_path}/ready ] && break; sleep 0.05; done
{_fw(RUN_ID, can)} 2>{tmp_path}/fw.err &
W=$!
sleep 0.5   # setup order only: the firmware subscribed before the plant starts
timeout 200 {_plant(out, RUN_ID, can)} 2>{tmp_path}/plant.err
echo "plant=$?"
wait $W; echo "fw=$?"
kill $F 2>/dev/null; wait $F 2>/dev/null
""", tmp_path)
    assert "plant=6" in r.stdout, (r.stdout, (tmp_path / "plant.err").read_text())
    # the firmware ends on the run's end sample (0), not by its silence watchdog (3)
    assert "fw=0" in r.stdout, (r.stdout, (tmp_path / "fw.err").read_text())
    st = json.loads((out / "run_stats.json").read_text())
    assert st["status"] == 6 and "rejected" in st["error"], st
    assert st["run_id"] == RUN_ID
    assert st["rejected_foreign"]["ADCS_CYCLE"] >= 1          # forged answers
    for ch in ("ADCS_CYCLE", "ADCS_TLM", "ADCS_EVENT", "CAN_TCU"):
        assert st["rejected_undecodable"][ch] >= 1, (ch, st)  # garbage
    assert st["rejected_by_firmware"] >= 2                    # forged samples + garbage
    # nothing forged was flown or used: the same CSV as an undisturbed run, a clean sim log
    assert (out / "sil.csv").read_bytes() == ref
    _log_clean(out / "sil_sim.lcmlog", ref_log)


def test_two_runs_on_one_network_both_not_ok(tmp_path):
    _need(tmp_path)
    ref, ref_log = _reference(tmp_path, False)
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    # Both plants wait for their firmware (re-publishing seq 0); firmware A comes up first
    # and sees plant B's samples, plant B sees firmware A's answers: an overlap by order.
    r = _netns(f"""
timeout 200 {_plant(a, 111, False)} 2>{tmp_path}/pa.err & PA=$!
timeout 200 {_plant(b, 222, False)} 2>{tmp_path}/pb.err & PB=$!
sleep 0.3
{_fw(111, False)} 2>{tmp_path}/fa.err & FA=$!
sleep 0.3
{_fw(222, False)} 2>{tmp_path}/fb.err & FB=$!
wait $PA; echo "a=$?"; wait $PB; echo "b=$?"; wait $FA; echo "fa=$?"; wait $FB; echo "fb=$?"
""", tmp_path)
    assert "a=6" in r.stdout and "b=6" in r.stdout, (
        r.stdout, (tmp_path / "pa.err").read_text(), (tmp_path / "pb.err").read_text())
    # each firmware ended on its own plant's end sample, not the other's, not by silence
    assert "fa=0" in r.stdout and "fb=0" in r.stdout, (
        r.stdout, (tmp_path / "fa.err").read_text(), (tmp_path / "fb.err").read_text())
    for d, rid in ((a, 111), (b, 222)):
        st = json.loads((d / "run_stats.json").read_text())
        assert st["status"] == 6 and "another run" in st["error"], st
        assert st["run_id"] == rid
        assert sum(st["rejected_foreign"].values()) + st["rejected_by_firmware"] >= 1
        assert (d / "sil.csv").read_bytes() == ref
        _log_clean(d / "sil_sim.lcmlog", ref_log)
    sa = json.loads((a / "run_stats.json").read_text())
    sb = json.loads((b / "run_stats.json").read_text())
    assert sa["rejected_by_firmware"] >= 1     # firmware A rejected plant B's samples
    assert sb["rejected_foreign"]["ADCS_CYCLE"] >= 1  # plant B rejected firmware A's answers


def test_sil_run_reports_a_forged_run_as_failed_with_the_counts(tmp_path):
    """tools/adcs_harness/run/sil_run.py (two processes, its own random run id) with a forger on its
    network: summary.json says failed, why, and the counts; the firmware ended on the end
    sample (no firmware failure in the error)."""
    _need(tmp_path)
    out = tmp_path / "out"
    (tmp_path / "forger.py").write_text(FORGER)
    r = _netns(f"""
{sys.executable} {tmp_path}/forger.py {BUILD}/gen/lcm/py {tmp_path}/ready &
F=$!
for i in $(seq 200); do [ -s {tmp_path}/ready ] && break; sleep 0.05; done
ADCS_SIL_IN_NETNS=1 timeout 200 {sys.executable} tools/adcs_harness/run/sil_run.py --build {BUILD} \\
    {SCN} --duration-s {DUR} --out {out} --no-plots --quiet
echo "run=$?"
kill $F 2>/dev/null; wait $F 2>/dev/null
""", tmp_path)
    assert "run=6" in r.stdout, (r.stdout, r.stderr)
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed" and "not from this run were rejected" in s["error"], s
    assert "firmware: exit 0" in s["error"], s["error"]  # not its silence watchdog's 3
    assert s["run_id"] and s["run_id"] > 0
    assert s["rejected_foreign"]["ADCS_CYCLE"] >= 1
    assert all(s["rejected_undecodable"][ch] >= 1
               for ch in ("ADCS_CYCLE", "ADCS_TLM", "ADCS_EVENT", "CAN_TCU"))
    assert s["rejected_by_firmware"] >= 2
