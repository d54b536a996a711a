"""A standard python-can tool watching a SIL-style run: firmware-side process and TCU
emulator on the LCM CAN channel, hil/bridge.py forwarding it onto an SLCAN pty, and
`python -m can.logger` on the other end of the pty.  Every command frame the firmware sent
must be in the tool's log and decode with the DBC.  Private network namespace, bounded."""
import json
import os
import shutil
import signal
import subprocess
import sys

import can
import pytest
from conftest import BUILD, ROOT

from hil.tcu_protocol import Protocol

DRIVER = BUILD / "host/can/can_tcu_driver"

# Background jobs of a non-interactive shell ignore SIGINT, and Python then installs no
# KeyboardInterrupt handler: restore it so can.logger closes its file cleanly on SIGINT.
# The log writer flushes each line, so the script can wait until every frame is in the file
# (a condition) instead of sleeping a guessed time before stopping the logger.
LOGGER = ("import signal, runpy; signal.signal(signal.SIGINT, signal.default_int_handler); "
          "import can.io.canutils as cu; w = cu.CanutilsLogWriter.on_message_received; "
          "cu.CanutilsLogWriter.on_message_received = lambda s, m: (w(s, m), s.file.flush()); "
          "runpy.run_module('can.logger', run_name='__main__')")

# Waits (bounded) until the logger's file holds as many command frames (ID < 0x200) as the
# driver reports having sent.
WAIT_LOGGED = r"""
import json, sys, time
sent = json.load(open(sys.argv[2]))["counters"]["tx_frames"]
deadline = time.monotonic() + 30.0
while True:
    try:
        lines = open(sys.argv[1]).read().splitlines()
    except OSError:
        lines = []
    # "(timestamp) channel ID#DATA [R|T]"
    n = sum(1 for ln in lines if len(ln.split()) >= 3 and int(ln.split()[2].split("#")[0], 16) < 0x200)
    if n >= sent or time.monotonic() > deadline:
        print(f"logged {n} of {sent} command frames", file=sys.stderr)
        break
    time.sleep(0.05)
"""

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
D="$1"; PY="$2"; DRV="$3"; LOGGER="$4"; WAIT_LOGGED="$5"
"$PY" hil/ptypair.py > "$D/ptys" & PP=$!
for i in $(seq 100); do [ -s "$D/ptys" ] && break; sleep 0.05; done
read A B < "$D/ptys"
"$PY" -c "$LOGGER" -i slcan -c "$B" -b 500000 -f "$D/bus.log" > "$D/logger.out" 2>&1 & LG=$!
"$PY" hil/bridge.py -i slcan -c "$A" --direction lcm-to-can 2> "$D/bridge.err" & BR=$!
"$PY" hil/tcu_emulator.py -i lcm -c CAN_TCU --duration 300 > "$D/emu.json" 2> "$D/emu.err" & EMU=$!
for i in $(seq 600); do grep -q ready "$D/emu.err" && grep -q bridge "$D/bridge.err" && grep -q Started "$D/logger.out" && break; sleep 0.05; done
# The telemetry timeout is generous: this test is about the tool seeing every frame, and a
# loaded machine may delay the Python emulator's answers past the flight default (100 ms).
# A loaded machine's Python emulator may not answer within 40 cycles: run until 40 cycles had
# a healthy link (bounded by --max-cycles), not for a guessed time.
"$DRV" --can lcm:CAN_TCU --cycles 40 --period-ms 20 --duty 0.5,-0.25,0.75 --on-time 0.015 \
    --tlm-timeout-ms 5000 --min-healthy 40 --max-cycles 1500 > "$D/fw.json"
"$PY" -c "$WAIT_LOGGED" "$D/bus.log" "$D/fw.json"
kill -INT $LG; wait $LG || true
kill $EMU $BR $PP; wait $EMU $BR $PP || true
"""


def test_can_logger_sees_the_lcm_can_channel(tmp_path):
    if not DRIVER.exists():
        pytest.fail(f"{DRIVER} not built")
    if shutil.which("unshare") is None or subprocess.run(
            ["unshare", "-n", "true"], capture_output=True).returncode != 0:
        pytest.skip("cannot create a private network namespace (unshare -n) for LCM udpm")
    (tmp_path / "run.sh").write_text(SCRIPT)
    with open(tmp_path / "out.txt", "w") as out:
        proc = subprocess.Popen(["unshare", "-n", "bash", str(tmp_path / "run.sh"), str(tmp_path),
                                 sys.executable, str(DRIVER), LOGGER, WAIT_LOGGED], cwd=ROOT, stdout=out,
                                stderr=subprocess.STDOUT, start_new_session=True)
        try:
            rc = proc.wait(timeout=240)  # the sum of the script's own bounded waits
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            pytest.fail("bridge/logger run did not finish in 240 s: " + (tmp_path / "out.txt").read_text())
    assert rc == 0, (tmp_path / "out.txt").read_text()
    fw = json.loads((tmp_path / "fw.json").read_text())
    assert fw["healthy"], fw  # the emulator answered (alive, telemetry within the timeout)
    assert fw["counters"]["rx_ok"] > 0
    p = Protocol()
    n_cmd = 0
    duty_seen = False
    for msg in can.LogReader(str(tmp_path / "bus.log")):
        d = p.check(msg.arbitration_id, bytes(msg.data), track=False)
        assert d.ok, (hex(msg.arbitration_id), d.error)
        if msg.arbitration_id < 0x200:
            n_cmd += 1
        if d.name == "TCU_CoilCmd" and d.signals["Coil_EnableX"]:
            duty_seen |= abs(d.signals["Coil_DutyX"] - 0.5) < 0.00025
    assert n_cmd == fw["counters"]["tx_frames"] >= 160  # 4 per cycle, 40 cycles or more
    assert duty_seen
