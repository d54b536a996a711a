#!/usr/bin/env python3
"""Bridge between the LCM-carried CAN channel of a SIL run (adcs_can_frame_t on CAN_TCU)
and any python-can bus, both ways, so the standard tools can watch or join a SIL run:

  python hil/bridge.py --lcm-url udpm://239.255.76.67:7667?ttl=0 -i udp_multicast -c 239.74.163.2
  python -m can.viewer -i udp_multicast -c 239.74.163.2
  python -m can.logger -i udp_multicast -c 239.74.163.2 -f run.asc
  cantools monitor -b udp_multicast -c 239.74.163.2 firmware/proto/tcu.dbc

(udp_multicast needs the msgpack package; or -i socketcan -c vcan0 where the kernel has
vcan; or, with no extra package and no kernel CAN, a pty pair from hil/ptypair.py:
bridge.py -i slcan -c <pty A>, python -m can.logger -i slcan -c <pty B> -f run.log).  Frames the bridge itself put on LCM (sender = BRIDGE) are not echoed back.

A SIL run rejects frames of another run (tools/adcs_harness/run/sil_run.py draws a random run identifier per
two-process run, and the run then fails): to join one, start it with --run-id N and give the
bridge the same --run-id N (it then forwards only that run's frames).  Without --run-id the
bridge forwards every run's frames to CAN (watching) and stamps 0 on frames to LCM.
"""
from __future__ import annotations

import argparse
import signal
import sys
import threading
import time

try:
    from hil import lcm_can
    from hil.tcu_protocol import add_bus_args, open_bus
except ImportError:
    import lcm_can
    from tcu_protocol import add_bus_args, open_bus


class Bridge:
    def __init__(self, lc, bus, channel=lcm_can.DEFAULT_CHANNEL, direction="both", run_id=None):
        """run_id: the SIL run joined (frames of others are dropped, counted in foreign);
        None: every run's frames go to CAN, frames to LCM carry 0."""
        self.lc, self.bus, self.channel, self.direction = lc, bus, channel, direction
        self.run_id = run_id
        self.to_can = self.to_lcm = self.dropped = self.foreign = 0
        self.seq = 0
        self._lock = threading.Lock()
        if direction in ("both", "lcm-to-can"):
            self.sub = lc.subscribe(channel, self._on_lcm)

    def _on_lcm(self, channel, data):
        import can
        try:
            m = lcm_can.can_frame_t().decode(data)
        except ValueError:
            self.dropped += 1
            return
        if self.run_id is not None and m.run_id != self.run_id:
            self.foreign += 1  # another run's (or forged): not the run joined
            return
        if m.sender == lcm_can.SENDER_BRIDGE:
            return  # our own, looped back
        msg = lcm_can.from_lcm(m)
        if msg is None:
            self.dropped += 1
            return
        try:
            self.bus.send(msg)
            self.to_can += 1
        except can.CanError:
            self.dropped += 1

    def forward_can(self, timeout=0.0):
        """Moves at most one frame from the CAN bus to LCM; True if it did."""
        if self.direction == "lcm-to-can":
            return False
        msg = self.bus.recv(timeout)
        if msg is None:
            return False
        with self._lock:
            m = lcm_can.to_lcm(msg, lcm_can.SENDER_BRIDGE, self.seq, run_id=self.run_id or 0)
            self.seq += 1
        self.lc.publish(self.channel, m.encode())
        self.to_lcm += 1
        return True

    def step(self, timeout_ms=5):
        """One round both ways (for single-threaded use and tests)."""
        self.lc.handle_timeout(timeout_ms)
        while self.forward_can(0.0):
            pass


def main(argv=None):
    import lcm
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_bus_args(ap, default_interface="udp_multicast", default_channel="239.74.163.2")
    ap.add_argument("--lcm-url", default=None, help="LCM provider URL (default LCM's own)")
    ap.add_argument("--lcm-channel", default=lcm_can.DEFAULT_CHANNEL,
                    help=f"LCM channel of the CAN frames (default {lcm_can.DEFAULT_CHANNEL})")
    ap.add_argument("--direction", choices=["both", "lcm-to-can", "can-to-lcm"], default="both")
    ap.add_argument("--duration", type=float, default=0.0, help="seconds, 0 = until SIGINT")
    ap.add_argument("--run-id", type=int, default=None, metavar="N",
                    help="join the SIL run started with --run-id N (default: watch any run, "
                         "frames to LCM carry 0)")
    args = ap.parse_args(argv)
    try:
        lc = lcm.LCM(args.lcm_url) if args.lcm_url else lcm.LCM()
    except (RuntimeError, OSError) as e:
        raise SystemExit(f"bridge: cannot open LCM {args.lcm_url or '(default)'}: {e}") from e
    bus = open_bus(args.interface, args.channel, args.bitrate)
    br = Bridge(lc, bus, args.lcm_channel, args.direction, args.run_id)
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())

    def can_side():
        while not stop.is_set():
            br.forward_can(0.05)

    th = threading.Thread(target=can_side, daemon=True)
    if args.direction != "lcm-to-can":  # (an idle spinning thread would starve LCM)
        th.start()
    print(f"bridge: LCM {args.lcm_channel} <-> {args.interface}:{args.channel}",
          file=sys.stderr, flush=True)
    t_end = time.monotonic() + args.duration if args.duration > 0 else None
    try:
        while not stop.is_set() and (t_end is None or time.monotonic() < t_end):
            lc.handle_timeout(50)
    finally:
        stop.set()
        if th.is_alive():
            th.join(timeout=1)
        print(f"bridge: {br.to_can} frames to CAN, {br.to_lcm} to LCM, {br.dropped} dropped"
              + (f", {br.foreign} of another run" if br.foreign else ""), file=sys.stderr)
        bus.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
