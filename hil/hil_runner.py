#!/usr/bin/env python3
"""HIL test runner: checks a torquer control unit on a CAN bus against the protocol in
firmware/proto/tcu.dbc.  The unit may be the real board behind an adapter, the python
emulator (hil/tcu_emulator.py) or a SIL run through hil/bridge.py.

Cases (each independent, bounded by timeouts):
  heartbeat       TCU_Heartbeat and TCU_Status arrive with valid CRC and counters
  command_ack     a coil command is acknowledged (AckCounter), coils active, current signs
  auto_stop       coils stop by themselves when OnTime runs out
  cmd_timeout     a unit left without commands switches off and reports CMD_TIMEOUT
  bad_crc         a corrupted command is rejected (CmdRejected+1, CMD_E2E), nothing actuated
  repeated        the same command frame twice is executed once
  self_test       TCU_Control self-test sets SelfTestPass
Exit status 0 only if every selected case passed; --json writes the results.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

try:
    from hil.tcu_protocol import FAULT, Protocol, add_bus_args, open_bus
except ImportError:
    from tcu_protocol import FAULT, Protocol, add_bus_args, open_bus


class CaseFailed(Exception):
    pass


class Runner:
    def __init__(self, bus, proto=None, timeout=1.0):
        self.bus = bus
        self.p = proto or Protocol()
        self.timeout = timeout
        self.rx_bad = 0

    # -- helpers
    def send(self, name, signals, counter=None, corrupt=False):
        import can
        fid, data = self.p.encode(name, signals, counter)
        if corrupt:
            data = bytes([data[0] ^ 0xFF]) + data[1:]
        self.bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
        return data[1] & 0xF

    def coil(self, duty, on_time, enable=(1, 1, 1), counter=None, corrupt=False):
        sig = {"Coil_DutyX": duty[0], "Coil_DutyY": duty[1], "Coil_DutyZ": duty[2],
               "Coil_EnableX": enable[0], "Coil_EnableY": enable[1], "Coil_EnableZ": enable[2],
               "Coil_OnTime": on_time}
        return self.send("TCU_CoilCmd", sig, counter, corrupt)

    def wait(self, name, pred=lambda s: True, timeout=None, collect=None):
        """Next valid frame `name` whose signals satisfy pred, or CaseFailed."""
        timeout = self.timeout if timeout is None else timeout
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end:
            msg = self.bus.recv(max(0.0, t_end - time.monotonic()))
            if msg is None:
                break
            d = self.p.check(msg.arbitration_id, bytes(msg.data), extended=msg.is_extended_id,
                             remote=msg.is_remote_frame)
            if not d.ok:
                if d.name is not None:
                    self.rx_bad += 1
                continue
            if collect is not None:
                collect.setdefault(d.name, []).append(d.signals)
            if d.name == name and pred(d.signals):
                return d.signals
        raise CaseFailed(f"no {name} matching the expectation within {timeout} s")

    def drain(self, seconds):
        """Reads (and checks) what arrives for `seconds`; 0 = only what is queued now."""
        seen = {}
        if seconds <= 0:
            while (msg := self.bus.recv(0.0)) is not None:
                d = self.p.check(msg.arbitration_id, bytes(msg.data))
                if d.ok:
                    seen.setdefault(d.name, []).append(d.signals)
            return seen
        try:
            self.wait("__none__", timeout=seconds, collect=seen)
        except CaseFailed:
            pass
        return seen

    # -- cases
    def case_heartbeat(self):
        self.wait("TCU_Heartbeat", timeout=max(self.timeout, 1.5))
        self.wait("TCU_Status")
        if self.rx_bad:
            raise CaseFailed(f"{self.rx_bad} telemetry frames failed CRC/counter checks")
        return "heartbeat and status valid"

    def case_command_ack(self):
        duty = (0.3, -0.3, 0.6)
        ctr = self.coil(duty, 0.5)
        st = self.wait("TCU_Status", lambda s: s["Sts_AckCounter"] == ctr)
        if not (st["Sts_CoilActiveX"] and st["Sts_CoilActiveY"] and st["Sts_CoilActiveZ"]):
            raise CaseFailed(f"acknowledged but coils not active: {st}")
        cur = self.wait("TCU_CoilCurrent")
        signs = [cur["Cur_X"] > 0, cur["Cur_Y"] < 0, cur["Cur_Z"] > 0]
        if not all(signs):
            raise CaseFailed(f"coil current signs do not follow the duty: {cur}")
        return f"ack {ctr}, currents {cur['Cur_X']:.4f} {cur['Cur_Y']:.4f} {cur['Cur_Z']:.4f} A"

    def case_auto_stop(self):
        ctr = self.coil((0.5, 0.5, 0.5), 0.05)
        self.wait("TCU_Status", lambda s: s["Sts_AckCounter"] == ctr)
        time.sleep(0.15)
        self.drain(0.0)
        st = self.wait("TCU_Status", timeout=max(self.timeout, 0.5))
        if st["Sts_CoilActiveX"] or st["Sts_CoilActiveY"] or st["Sts_CoilActiveZ"]:
            raise CaseFailed(f"coils still active 0.1 s after OnTime ran out: {st}")
        cur = self.wait("TCU_CoilCurrent")
        if max(abs(cur["Cur_X"]), abs(cur["Cur_Y"]), abs(cur["Cur_Z"])) > 0.01:
            raise CaseFailed(f"current still flowing after OnTime: {cur}")
        return "coils off after OnTime"

    def case_cmd_timeout(self):
        ctr = self.coil((0.4, 0.4, 0.4), 2.0)
        self.wait("TCU_Status", lambda s: s["Sts_AckCounter"] == ctr)
        st = self.wait("TCU_Status", lambda s: int(s["Sts_Faults"]) & FAULT["CMD_TIMEOUT"],
                       timeout=max(self.timeout, 1.0))
        if st["Sts_CoilActiveX"] or st["Sts_CoilActiveY"] or st["Sts_CoilActiveZ"]:
            raise CaseFailed(f"CMD_TIMEOUT reported but coils active: {st}")
        return "CMD_TIMEOUT and coils off without commands"

    def stop_coils(self):
        """Commands all coils off and waits for the acknowledge (a clean start per case)."""
        ctr = self.coil((0.0, 0.0, 0.0), 0.0, enable=(0, 0, 0))
        return self.wait("TCU_Status", lambda s: s["Sts_AckCounter"] == ctr and
                         not (s["Sts_CoilActiveX"] or s["Sts_CoilActiveY"] or s["Sts_CoilActiveZ"]))

    def case_bad_crc(self):
        before = self.stop_coils()
        self.coil((0.7, 0.7, 0.7), 0.5, corrupt=True)
        st = self.wait("TCU_Status",
                       lambda s: s["Sts_CmdRejected"] == (before["Sts_CmdRejected"] + 1) % 256)
        if not int(st["Sts_Faults"]) & FAULT["CMD_E2E"]:
            raise CaseFailed(f"rejection not flagged CMD_E2E: {st}")
        if st["Sts_CmdAccepted"] != before["Sts_CmdAccepted"] or st["Sts_CoilActiveX"]:
            raise CaseFailed(f"corrupted command executed: {st}")
        return "corrupted command rejected"

    def case_repeated(self):
        before = self.stop_coils()
        ctr = self.p.tx_ctr.get("TCU_CoilCmd", 0)
        self.coil((0.2, 0.2, 0.2), 0.05, counter=ctr)
        self.p.tx_ctr["TCU_CoilCmd"] = (ctr + 1) & 0xF
        self.coil((0.2, 0.2, 0.2), 0.05, counter=ctr)  # the same frame again
        seen = self.drain(0.3)
        last = seen.get("TCU_Status", [before])[-1]
        acc = (last["Sts_CmdAccepted"] - before["Sts_CmdAccepted"]) % 256
        rej = (last["Sts_CmdRejected"] - before["Sts_CmdRejected"]) % 256
        if acc != 1 or rej != 1:
            raise CaseFailed(f"expected 1 accepted + 1 rejected, got {acc} + {rej}")
        return "repeat rejected"

    def case_self_test(self):
        self.send("TCU_Control", {"Ctl_Command": 1, "Ctl_Key": 0})
        self.wait("TCU_Status", lambda s: s["Sts_SelfTestPass"] == 1)
        return "self-test passed"

    CASES = ["heartbeat", "command_ack", "auto_stop", "cmd_timeout", "bad_crc", "repeated",
             "self_test"]

    def run(self, cases=None):
        results = []
        for name in cases or self.CASES:
            t0 = time.monotonic()
            try:
                detail = getattr(self, "case_" + name)()
                ok = True
            except CaseFailed as e:
                ok, detail = False, str(e)
            results.append({"case": name, "passed": ok, "detail": detail,
                            "seconds": round(time.monotonic() - t0, 3)})
            self.drain(0.05)
        return results


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_bus_args(ap)
    ap.add_argument("--cases", nargs="*", choices=Runner.CASES, default=None,
                    help="cases to run (default all)")
    ap.add_argument("--timeout", type=float, default=1.0, help="[s] per expectation")
    ap.add_argument("--json", metavar="FILE", help="write the results as JSON")
    args = ap.parse_args(argv)
    bus = open_bus(args.interface, args.channel, args.bitrate)
    try:
        results = Runner(bus, timeout=args.timeout).run(args.cases)
    finally:
        bus.shutdown()
    for r in results:
        print(f"[{'PASS' if r['passed'] else 'FAIL'}] {r['case']:12s} {r['seconds']:6.2f}s  "
              f"{r['detail']}")
    n_fail = sum(not r["passed"] for r in results)
    print(f"{len(results) - n_fail} passed, {n_fail} failed")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    return 1 if n_fail else 0


if __name__ == "__main__":
    sys.exit(main())
