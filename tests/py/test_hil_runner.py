"""HIL runner against the emulator: passes on a good unit, catches a broken one.  In-process
on python-can's virtual bus, and once as two CLI processes over SLCAN on a pty pair."""
import subprocess
import sys
import threading

import can
import pytest
from conftest import ROOT

from hil.hil_runner import Runner
from hil.ptypair import PtyPair
from hil.tcu_emulator import TcuEmulator


def run_against(defect=None, cases=None):
    b_unit = can.Bus(interface="virtual", channel=f"hil_{defect}", receive_own_messages=False)
    b_test = can.Bus(interface="virtual", channel=f"hil_{defect}", receive_own_messages=False)
    emu = TcuEmulator(b_unit, defect=defect)
    stop = threading.Event()

    def loop():
        while not stop.is_set():
            emu.poll(0.005)
    th = threading.Thread(target=loop, daemon=True)
    th.start()
    try:
        return {r["case"]: r for r in Runner(b_test).run(cases)}
    finally:
        stop.set()
        th.join(timeout=2)
        b_unit.shutdown()
        b_test.shutdown()


def test_good_unit_passes_every_case():
    res = run_against()
    assert set(res) == set(Runner.CASES)
    failed = {k: v["detail"] for k, v in res.items() if not v["passed"]}
    assert not failed


def test_unit_without_auto_stop_fails():
    res = run_against("no_auto_stop", ["heartbeat", "command_ack", "auto_stop", "cmd_timeout"])
    assert res["heartbeat"]["passed"] and res["command_ack"]["passed"]
    assert not res["auto_stop"]["passed"]
    assert not res["cmd_timeout"]["passed"]


def test_runner_cli_over_slcan_pty(tmp_path):
    with PtyPair() as pp:
        a, b = pp.paths
        emu = subprocess.Popen([sys.executable, str(ROOT / "hil/tcu_emulator.py"), "-i", "slcan",
                                "-c", b, "--duration", "30"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            assert "ready" in emu.stderr.readline()
            out = tmp_path / "hil.json"
            r = subprocess.run([sys.executable, str(ROOT / "hil/hil_runner.py"), "-i", "slcan",
                                "-c", a, "-b", "500000", "--cases", "heartbeat", "command_ack",
                                "bad_crc", "self_test", "--json", str(out)],
                               capture_output=True, text=True, timeout=60)
        finally:
            emu.terminate()
            emu.communicate(timeout=10)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "4 passed, 0 failed" in r.stdout
    assert out.exists()


@pytest.mark.parametrize("tool", ["tcu_emulator", "monitor", "bridge", "hil_runner", "ptypair"])
def test_cli_help_and_bad_option(tool):
    h = subprocess.run([sys.executable, str(ROOT / f"hil/{tool}.py"), "--help"],
                       capture_output=True, text=True, timeout=30)
    assert h.returncode == 0 and "usage" in h.stdout
    bad = subprocess.run([sys.executable, str(ROOT / f"hil/{tool}.py"), "--no-such-option"],
                         capture_output=True, text=True, timeout=30)
    assert bad.returncode == 2 and "unrecognized arguments" in bad.stderr


def test_unopenable_bus_is_a_clear_error():
    r = subprocess.run([sys.executable, str(ROOT / "hil/monitor.py"), "-i", "slcan", "-c",
                        "/nonexistent/tty0", "--count", "1"],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode != 0 and "cannot open CAN bus slcan:/nonexistent/tty0" in r.stderr
