"""The hil/ tools survive a malformed SLCAN line on the serial line: python-can's slcan
reader raises on it (ValueError from fromhex, IndexError on a short line); the tools' bus
(hil/tcu_protocol.open_bus -> TolerantBus) counts it, skips it, and goes on with the next
frame.  Truth: the frames written to the pty by hand."""
import json
import os
import pty
import select
import subprocess
import sys
import time

from conftest import ROOT

from hil.tcu_protocol import open_bus

GOOD1 = b"t1238DEADBEEF01020304\r"
BAD = [b"t12380GGHHIIJJKKLLMM\r", b"t1\r", b"tZZZ1AA\r"]
GOOD2 = b"t45621122\r"


def test_tolerant_bus_skips_malformed_lines_and_counts_them():
    master, slave = pty.openpty()
    try:
        bus = open_bus("slcan", os.ttyname(slave))
        os.write(master, GOOD1 + b"".join(BAD) + GOOD2)
        got = []
        t_end = time.monotonic() + 20.0
        while len(got) < 2 and time.monotonic() < t_end:
            m = bus.recv(0.5)
            if m is not None:
                got.append((m.arbitration_id, bytes(m.data)))
        assert got == [(0x123, bytes.fromhex("DEADBEEF01020304")), (0x456, bytes.fromhex("1122"))]
        assert bus.rx_malformed == len(BAD)
        assert bus.last_error
        bus.shutdown()
    finally:
        os.close(master)
        os.close(slave)


def test_monitor_goes_on_after_a_malformed_line():
    master, slave = pty.openpty()
    try:
        p = subprocess.Popen([sys.executable, str(ROOT / "hil" / "monitor.py"), "-i", "slcan", "-c",
                              os.ttyname(slave), "--json", "--count", "2", "--duration", "60"],
                             cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # Write only once the monitor has opened the channel (SLCAN's "O\r" reaches the
        # device side): a fixed sleep lost the lines to a slow start on a loaded machine.
        seen, deadline = b"", time.monotonic() + 90
        while b"O\r" not in seen:
            assert time.monotonic() < deadline and p.poll() is None, "monitor never opened the channel"
            if select.select([master], [], [], 0.5)[0]:
                seen += os.read(master, 256)
        os.write(master, BAD[0] + GOOD1 + BAD[1] + GOOD2)
        out, err = p.communicate(timeout=120)
        assert p.returncode == 0, err
        assert "Traceback" not in err
        recs = [json.loads(line) for line in out.splitlines() if line.strip()]
        assert len(recs) == 2
        assert "2 malformed lines from the device skipped" in err
    finally:
        os.close(master)
        os.close(slave)
