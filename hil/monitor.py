#!/usr/bin/env python3
"""Bus monitor for the TCU link: decodes every frame with firmware/proto/tcu.dbc, checks
the E2E CRC and counter, names fault bits.  Reads a python-can bus, or the LCM-carried
CAN channel of a SIL run directly (--lcm).  One line per frame, or JSON lines (--json).
"""
from __future__ import annotations

import argparse
import json
import sys
import time

try:
    from hil import lcm_can
    from hil.tcu_protocol import LINK_FAULT_BITS, Protocol, add_bus_args, fault_names, open_bus
except ImportError:
    import lcm_can
    from tcu_protocol import LINK_FAULT_BITS, Protocol, add_bus_args, fault_names, open_bus


def describe(proto: Protocol, arb_id, data, extended=False, remote=False, t=None):
    d = proto.check(arb_id, bytes(data), extended=extended, remote=remote)
    rec = {"t": t, "id": arb_id, "name": d.name, "ok": d.ok, "error": d.error,
           "counter": d.counter, "data": bytes(data).hex(),
           "signals": {k: v for k, v in d.signals.items()
                       if not k.endswith("_CRC") and not k.endswith("_Counter")}}
    if d.name == "TCU_Status" and d.signals:
        rec["faults"] = fault_names(int(d.signals["Sts_Faults"]))
    if d.name == "ADCS_Heartbeat" and d.signals:
        rec["link_faults"] = fault_names(int(d.signals["AHb_LinkFaults"]), LINK_FAULT_BITS)
    return rec


def fmt(rec):
    sig = " ".join(f"{k.split('_', 1)[1]}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}"
                   for k, v in rec["signals"].items())
    status = "ok " if rec["ok"] else f"BAD:{rec['error']}"
    extra = ""
    if rec.get("faults"):
        extra = " faults=" + ",".join(rec["faults"])
    if rec.get("link_faults"):
        extra += " link=" + ",".join(rec["link_faults"])
    return (f"{rec['t']:12.6f} {rec['id']:03X} {rec['name'] or '?':16s} {status:12s} "
            f"ctr={rec['counter'] if rec['counter'] is not None else '-'} {sig}{extra}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_bus_args(ap)
    ap.add_argument("--lcm", action="store_true", help="read the LCM CAN channel instead")
    ap.add_argument("--lcm-url", default=None, help="LCM provider URL (with --lcm)")
    ap.add_argument("--lcm-channel", default=lcm_can.DEFAULT_CHANNEL)
    ap.add_argument("--count", type=int, default=0, help="stop after N frames (0 = no limit)")
    ap.add_argument("--duration", type=float, default=0.0, help="stop after S seconds")
    ap.add_argument("--json", action="store_true", help="JSON lines instead of text")
    args = ap.parse_args(argv)
    proto = Protocol()
    n = 0
    bad = 0
    t_end = time.monotonic() + args.duration if args.duration > 0 else None

    def out(rec):
        nonlocal n, bad
        n += 1
        bad += not rec["ok"]
        print(json.dumps(rec) if args.json else fmt(rec), flush=True)

    def done():
        return (args.count and n >= args.count) or (t_end and time.monotonic() >= t_end)

    bus = None
    if args.lcm:
        import lcm
        lc = lcm.LCM(args.lcm_url) if args.lcm_url else lcm.LCM()
        cls = lcm_can.can_frame_t()

        def on(ch, data):
            m = cls.decode(data)
            out(describe(proto, m.id, bytes(m.data[:max(0, min(m.dlc, 8))]), m.extended, m.rtr,
                         m.t_us / 1e6))
        lc.subscribe(args.lcm_channel, on)
        while not done():
            lc.handle_timeout(50)
    else:
        bus = open_bus(args.interface, args.channel, args.bitrate)
        try:
            while not done():
                msg = bus.recv(0.05)
                if msg is not None:
                    out(describe(proto, msg.arbitration_id, msg.data, msg.is_extended_id,
                                 msg.is_remote_frame, msg.timestamp))
        except KeyboardInterrupt:
            pass
        finally:
            bus.shutdown()
    malformed = getattr(bus, "rx_malformed", 0)
    print(f"monitor: {n} frames, {bad} failed checks" +
          (f", {malformed} malformed lines from the device skipped" if malformed else ""), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
