"""SIL transport: the firmware-side process with the LCM CAN backend against the TCU
emulator on the LCM channel, two processes inside a private network namespace (LCM udpm
stays inside), with lcm-logger recording: the frames either side sent are in the log, in
order, and each decodes with the DBC.  The logger is a third UDP receiver: under load the
kernel may drop datagrams to it (seen: 191 of 192 in a fresh root, 162 of 168 in a loaded
CI run), so the log may miss up to 10 % of the frames -- what it caught must be in order and
pass the DBC and E2E checks; the link's own counters (the firmware's rx_ok and health, the
emulator's accepted and rejected) are the lossless check."""
import json
import os
import shutil
import signal
import subprocess
from pathlib import Path

import lcm
import pytest
from conftest import BUILD, ROOT

from hil import lcm_can
from hil.tcu_protocol import Protocol

DRIVER = BUILD / "host/can/can_tcu_driver"

SCRIPT = r"""
set -e
ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
# Every LCM node (C and Python) gets a 4 MB receive buffer (as large as net.core.rmem_max
# allows): on a loaded machine a starved receiver otherwise loses datagrams (seen: 249 of
# 264 frames logged).
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
# The script waits on the Python tools' status lines ("Started", "ready"): unbuffered, or a
# run without PYTHONUNBUFFERED in its environment (CI, a fresh root) sees them only at exit.
export PYTHONUNBUFFERED=1
D="$1"; PY="$2"; DRV="$3"; LOGGER="$4"; SENDER_ADCS="$5"
"$LOGGER" -q -c "CAN_TCU|ADCS_TEST_PROBE" "$D/can.lcmlog" & LOG=$!
"$PY" hil/tcu_emulator.py -i lcm -c CAN_TCU --duration 300 > "$D/emu.json" 2> "$D/emu.err" & EMU=$!
for i in $(seq 200); do grep -q ready "$D/emu.err" && break; sleep 0.05; done
"$PY" tests/e2e/lcm_wait.py ready "$D/can.lcmlog"
"$DRV" --can lcm:CAN_TCU --cycles 40 --period-ms 20 --duty 0.5,-0.25,0.75 --on-time 0.015 \
    --min-healthy 40 --max-cycles 1500 > "$D/fw.json"
N=$("$PY" -c 'import json, sys; print(json.load(open(sys.argv[1]))["counters"]["tx_frames"])' "$D/fw.json")
# a starved logger (a loaded machine) catches up; the wait ends early.  UDP gives no
# delivery guarantee, so a datagram the kernel dropped never arrives: the test bounds the
# loss instead of failing the script on it.
"$PY" tests/e2e/lcm_wait.py count "$D/can.lcmlog" CAN_TCU "$N" --sender "$SENDER_ADCS" --timeout-s 30 || true
kill $EMU; wait $EMU || true
kill -INT $LOG; wait $LOG || true
"""


def test_lcm_can_two_processes_logged(tmp_path):
    import sys
    if not DRIVER.exists():
        pytest.fail(f"{DRIVER} not built")
    if shutil.which("unshare") is None or subprocess.run(
            ["unshare", "-n", "true"], capture_output=True).returncode != 0:
        pytest.skip("cannot create a private network namespace (unshare -n) for LCM udpm")
    # the real logger binary (the venv's lcm-logger is a Python wrapper around it)
    logger = Path(lcm.__file__).resolve().parent.parent / "bin/lcm-logger"
    assert logger.exists(), logger
    (tmp_path / "run.sh").write_text(SCRIPT)
    with open(tmp_path / "out.txt", "w") as out:
        proc = subprocess.Popen(["unshare", "-n", "bash", str(tmp_path / "run.sh"),
                                 str(tmp_path), sys.executable, str(DRIVER), str(logger),
                                 str(lcm_can.SENDER_ADCS)],
                                cwd=ROOT, stdout=out, stderr=subprocess.STDOUT,
                                start_new_session=True)
        try:
            rc = proc.wait(timeout=240)  # the sum of the script's own bounded waits
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)  # the whole group: nothing left behind
            proc.wait()
            pytest.fail("LCM SIL CAN run did not finish in 240 s: " +
                        (tmp_path / "out.txt").read_text())
    assert rc == 0, (tmp_path / "out.txt").read_text()
    fw = json.loads((tmp_path / "fw.json").read_text())
    emu = json.loads((tmp_path / "emu.json").read_text().strip().splitlines()[-1])
    assert fw["healthy"] and fw["counters"]["rx_ok"] > 100
    assert fw["counters"]["rx_bad_id"] == 0  # own frames are not looped back
    assert emu["accepted"] >= 38 and emu["rejected"] == 0
    assert emu["last_command"]["duty"] == pytest.approx([0.5, -0.25, 0.75], abs=0.00025)
    # the log holds every frame, and each decodes and passes the E2E checks
    cls = lcm_can.can_frame_t()
    by_sender = {lcm_can.SENDER_ADCS: [], lcm_can.SENDER_TCU: []}
    for ev in lcm.EventLog(str(tmp_path / "can.lcmlog"), "r"):
        if ev.channel == "CAN_TCU":
            m = cls.decode(ev.data)
            by_sender[m.sender].append(m)
    n_tx = fw["counters"]["tx_frames"]
    assert n_tx >= 160
    lost_max = max(1, n_tx // 10)
    assert n_tx - lost_max <= len(by_sender[lcm_can.SENDER_ADCS]) <= n_tx
    assert len(by_sender[lcm_can.SENDER_TCU]) >= fw["counters"]["rx_ok"] - lost_max
    for sender, frames in by_sender.items():
        p = Protocol()  # per direction: counters are per message and sender
        seqs = [m.seq for m in frames]
        assert seqs == sorted(set(seqs)), sender  # in order, no duplicates
        assert seqs[-1] - seqs[0] + 1 - len(seqs) <= lost_max, sender  # gaps bounded
        for m in frames:
            d = p.check(m.id, bytes(m.data[:m.dlc]))
            assert d.ok, (sender, hex(m.id), d.error)
