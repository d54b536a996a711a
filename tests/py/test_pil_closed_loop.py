"""Closed-loop PIL: the flight image (adcs_flight_stm32f4_pil.elf) on QEMU's netduinoplus2
flies against the plant, and the run is held to the host build's SIL run of the same scenario
(the truth here is the independent host build: a different compiler, libm and FPU).  Also the
link's faults: a board reset in mid-run, a board whose watchdog resets it, and a board that
stops answering.  Every wait is bounded; nothing depends on the machine being idle."""
import json
import os
import subprocess
import sys

import pytest
from conftest import BUILD, ROOT

ELF = BUILD / "arm-m4f" / "adcs_flight_stm32f4_pil.elf"
PIL1 = BUILD / "host" / "sil" / "adcs_pil1"
SAFE, DETUMBLE = 0, 1

pytestmark = pytest.mark.skipif(not ELF.exists() or not PIL1.exists(),
                                reason="PIL image or adcs_pil1 not built (make test builds them)")


def sil_run(out, *extra, env=None, duration=120):
    cmd = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), "default", "--build", str(BUILD), "--pil",
           "--can", "--duration-s", str(duration), "--no-plots", "--quiet", "--timeout-s", "60",
           "--out", str(out), *extra]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=1800,
                          env=dict(os.environ, **(env or {})))


def transitions(out):
    st = json.loads((out / "run_stats.json").read_text())
    return [(m["t_s"], m["from"], m["to"]) for m in st["mode_transitions"]]


def test_short_closed_loop_agrees_with_the_sil(tmp_path):
    out = tmp_path / "loop"
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "adcs_harness" / "pil" / "pil_loop.py"), "default", "--build", str(BUILD),
                        "--duration-s", "300", "--out", str(out)], capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stdout + r.stderr
    c = json.loads((out / "compare.json").read_text())
    assert all(c["checks"].values()), c["checks"]
    assert c["mode_transitions"]["pil"] == c["mode_transitions"]["sil"]
    # M4F and host single precision with contraction off: the same commands to within the
    # libm differences (newlib against glibc: a few float ulps, which the loop can grow)
    assert c["command_diff_first_600s"]["pwm_max"] <= 1e-3
    assert c["command_diff_first_600s"]["voltage_max_V"] <= 1e-2
    tg = c["target"]
    assert tg["cycles"] == 3000
    assert 1000 < tg["insns_per_cycle"]["mean"] < 1e6
    assert 1000 < tg["stack_used_bytes"] < 8192  # painted high-water mark inside the reserve
    assert tg["frames_bad"] == 0 and tg["slcan_errors"] == 0 and tg["seq_gaps"] == 0
    assert "closed-loop PIL vs SIL" in r.stdout


def test_board_reset_mid_run_reboots_in_safe_and_detumbles_again(tmp_path):
    out = tmp_path / "reset"
    r = sil_run(out, "--pil-reset-at-s", "60")
    assert r.returncode == 0, r.stderr
    assert "board reset at t = 60.0 s" in r.stderr
    # SAFE after the reset, DETUMBLE again after the 10 s SAFE hold (mode.safe_hold_s)
    assert transitions(out) == [(10.0, SAFE, DETUMBLE), (60.0, DETUMBLE, SAFE), (70.0, SAFE, DETUMBLE)]
    tg = json.loads((out / "summary.json").read_text())["target"]
    assert tg["boots"] == 4  # two starts, each: BOOT after reset + BOOT confirming the stored set


def test_watchdog_reset_is_recovered_and_reported(tmp_path):
    out = tmp_path / "hang"
    r = sil_run(out, env={"ADCS_PIL_HANG_AT_S": "40"}, duration=80)
    assert r.returncode == 0, r.stderr
    assert "the board reset itself at t = 40.1 s" in r.stderr and "reset cause 1" in r.stderr
    tr = transitions(out)
    assert tr[0] == (10.0, SAFE, DETUMBLE)
    assert tr[1][1:] == (DETUMBLE, SAFE) and 40.0 <= tr[1][0] <= 40.2
    assert tr[2][1:] == (SAFE, DETUMBLE)


def test_silent_board_is_reported_with_its_cycle(tmp_path):
    out = tmp_path / "stop"
    cmd = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), "default", "--build", str(BUILD), "--pil",
           "--can", "--duration-s", "60", "--no-plots", "--quiet", "--timeout-s", "5", "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600,
                       env=dict(os.environ, ADCS_PIL_STOP_AT_S="20"))
    assert r.returncode != 0
    assert "stopped answering at cycle 200" in r.stderr
    assert "Traceback" not in r.stderr
    st = json.loads((out / "run_stats.json").read_text())
    assert st["status"] != 0 and st["cycles"] == 200  # the lockstep-timeout exit, outputs kept
    assert (out / "sil.csv").exists() and (out / "qemu.log").exists()
