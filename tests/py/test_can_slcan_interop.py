"""The firmware side (C link manager + C SLCAN backend, a separate process) against the
python-can TCU emulator (python-can's own `slcan` interface, another process) over a pair of
pseudo-terminals.  Truth: what the emulator says it received, and what it was told to
report (I = 0.25 A * duty, wheel speed = 10 * V).  Every run is bounded by timeouts."""
import json
import os
import subprocess
import sys

import pytest
from conftest import BUILD, ROOT

from hil.ptypair import PtyPair

DRIVER = BUILD / "host/can/can_tcu_driver"
DUTY = (0.5, -0.25, 0.75)
WHEEL_V = (2.0, -1.0, 0.5)


def need_driver():
    if not DRIVER.exists():
        pytest.fail(f"{DRIVER} not built (make BUILD=... {DRIVER})")


def run_pair(inject="none", cycles=50, period_ms=20, extra_driver=(), extra_emu=()):
    need_driver()
    with PtyPair() as pp:
        a, b = pp.paths
        emu = subprocess.Popen(
            [sys.executable, str(ROOT / "hil/tcu_emulator.py"), "-i", "slcan", "-c", b,
             "--duration", "20", "--inject", inject, *extra_emu],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            ready = emu.stderr.readline()
            assert "ready" in ready, f"emulator did not start: {ready}{emu.stderr.read()}"
            drv = subprocess.run(
                [str(DRIVER), "--can", f"slcan:{a}@500000", "--cycles", str(cycles),
                 "--period-ms", str(period_ms), "--duty", ",".join(map(str, DUTY)),
                 "--on-time", "0.015", "--wheel-volt", ",".join(map(str, WHEEL_V)),
                 "--tlm-timeout-ms", "300",  # the link's default; slack for a loaded machine
                 *extra_driver],
                capture_output=True, text=True, timeout=30)
        finally:
            emu.terminate()
            try:
                out, err = emu.communicate(timeout=10)
            except subprocess.TimeoutExpired:
                emu.kill()
                out, err = emu.communicate()
    assert drv.returncode == 0, f"driver failed ({drv.returncode}): {drv.stderr}"
    fw = json.loads(drv.stdout)
    tcu = json.loads(out.strip().splitlines()[-1])
    return fw, tcu


def assert_safe(fw):
    ls = fw["last_sent"]
    assert ls["duty"] == [0.0, 0.0, 0.0] and ls["enable"] == [0, 0, 0] and ls["on_time_s"] == 0
    assert not fw["healthy"]


def test_duties_arrive_and_telemetry_is_consumed():
    fw, tcu = run_pair()
    # commands: every cycle's coil command reached the unit intact
    assert tcu["rejected"] == 0 and tcu["rx_errors"] == {}
    assert tcu["accepted"] >= fw["cycles"] - 2
    last = tcu["last_command"]
    for got, want in zip(last["duty"], DUTY):
        assert got == pytest.approx(want, abs=0.00025)  # half an LSB of 0.0005
    assert last["enable"] == [True, True, True]
    assert last["on_time"] == pytest.approx(0.015, abs=0.0005)
    # telemetry: the firmware decoded what the unit was told to report
    assert fw["healthy"] and fw["link_faults"] == 0
    assert fw["first_healthy_cycle"] <= 3 and fw["healthy_cycles"] >= fw["cycles"] - 3
    c = fw["counters"]
    assert c["rx_ok"] >= 3 * (fw["cycles"] - 3)
    assert c["rx_bad_crc"] == c["rx_bad_dlc"] == c["rx_repeated"] == c["rx_stale"] == 0
    for got, d in zip(fw["telemetry"]["current_A"], DUTY):
        assert got == pytest.approx(0.25 * d, abs=1e-4)
    for got, v in zip(fw["telemetry"]["wheel_speed"], WHEEL_V):
        assert got == pytest.approx(10 * v, abs=0.05)
    assert fw["telemetry"]["supply_V"] == pytest.approx(28.0, abs=0.01)
    assert fw["backend"]["rx_errors"] == 0


@pytest.mark.parametrize("inject,counter,flag", [
    ("bad_crc", "rx_bad_crc", "TLM_TIMEOUT"),
    ("bad_dlc", "rx_bad_dlc", "TLM_TIMEOUT"),
    ("unknown_id", "rx_bad_id", "TLM_TIMEOUT"),
    ("ext_id", "rx_bad_flags", "TLM_TIMEOUT"),
    ("repeat", "rx_repeated", "TLM_TIMEOUT"),
    ("stale", "rx_stale", "TLM_TIMEOUT"),
    ("silence", "tlm_timeouts", "TLM_TIMEOUT"),
    ("fault", "unit_faults", "UNIT_FAULT"),
])
def test_bad_input_rejected_counted_and_safe(inject, counter, flag):
    from hil.tcu_protocol import LINK_FAULT_BITS
    fw, tcu = run_pair(inject)
    c = fw["counters"]
    assert c[counter] > 0, c
    # the good answers before the injection were accepted, and then the link fell back
    assert fw["first_healthy_cycle"] >= 0
    assert fw["link_faults"] & (1 << LINK_FAULT_BITS.index(flag)), fw["link_faults"]
    assert_safe(fw)
    assert c["safe_cycles"] >= 10
    # the unit was told: the commands it got at the end were the safe ones
    assert tcu["last_command"]["enable"] == [False, False, False]
    assert tcu["last_command"]["duty"] == [0.0, 0.0, 0.0]
    if inject == "fault":
        assert fw["telemetry"]["tcu_faults"] & 1  # OVERCURRENT_X reported to the app
        assert fw["telemetry"]["tcu_state"] == 4


def test_socketcan_backend_or_clear_skip():
    need_driver()
    r = subprocess.run([str(DRIVER), "--can", "socketcan:vcan0", "--cycles", "3"],
                       capture_output=True, text=True, timeout=10)
    if r.returncode == 3 and ("no CAN support" in r.stderr or "no interface" in r.stderr):
        pytest.skip(f"SocketCAN not available here: {r.stderr.strip()}")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["backend"]["kind"] == "socketcan"


def test_driver_rejects_bad_options():
    need_driver()
    for args in (["--can", "nope:x"], ["--can", "slcan:/nonexistent/tty"],
                 ["--can", "slcan:/dev/null@123"], ["--duty", "1,2"], []):
        r = subprocess.run([str(DRIVER), *args], capture_output=True, text=True, timeout=10)
        assert r.returncode != 0 and r.stderr.strip(), args
