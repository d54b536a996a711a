#!/usr/bin/env python3
"""TCU emulator: the torquer control unit on any python-can bus (slcan pty, socketcan,
virtual, a real adapter), speaking firmware/proto/tcu.dbc through cantools.

It accepts TCU_CoilCmd / ADCS_Sync / TCU_Control / WHL_VoltageCmd with the same E2E checks
as the flight unit, answers every accepted coil command with TCU_Status (acknowledge),
TCU_CoilCurrent and WHL_Speed, sends TCU_Thermal and TCU_Heartbeat every 5th answer, and
stops the coils after OnTime or the command timeout.  Without commands it still sends that
telemetry every --period seconds (TCU_Thermal and TCU_Heartbeat every 0.5 s).  Currents follow the commanded duty
(I = duty * --full-current while the coil is on).  --inject makes it misbehave on purpose
for the firmware's bad-input tests.  At exit it prints a JSON summary on stdout.
"""
from __future__ import annotations

import argparse
import json
import signal
import sys
import time

try:
    from hil.tcu_protocol import FAULT, Protocol, add_bus_args, open_bus
except ImportError:  # run as a script from hil/
    from tcu_protocol import FAULT, Protocol, add_bus_args, open_bus

INJECT = ["none", "bad_crc", "bad_dlc", "unknown_id", "repeat", "stale", "silence",
          "fault", "ext_id"]


class TcuEmulator:
    def __init__(self, bus, proto: Protocol | None = None, *, full_current=0.25,
                 cmd_timeout=0.3, inject="none", inject_after=5, defect=None,
                 period=0.1, clock=time.monotonic):
        self.bus, self.p = bus, proto or Protocol()
        self.full_current, self.cmd_timeout = full_current, cmd_timeout
        self.inject, self.inject_after, self.defect = inject, inject_after, defect
        self.clock = clock
        self.t0 = clock()
        self.duty = [0.0, 0.0, 0.0]
        self.enable = [False, False, False]
        self.t_cmd = None
        self.t_off = 0.0
        self.ack = 0
        self.accepted = self.rejected = 0
        self.rx_errors: dict[str, int] = {}
        self.answers = 0
        self.latched = 0
        self.e2e_pending = False
        self.self_test_pass = False
        self.boot_count = 0
        self.history: list[dict] = []   # accepted coil commands
        self.wheel_v = [0.0, 0.0, 0.0]
        self.last_status = None
        self.period = period
        self.last_answer = -1e9
        self.last_slow = -1e9

    # -- what the coils do now
    def coil_duty(self, t=None):
        t = self.clock() if t is None else t
        if self.t_cmd is None or t - self.t_cmd > self.cmd_timeout:
            return [0.0, 0.0, 0.0]
        if t >= self.t_off and self.defect != "no_auto_stop":
            return [0.0, 0.0, 0.0]
        return [d if (e and not self.latched & (1 << k)) else 0.0
                for k, (d, e) in enumerate(zip(self.duty, self.enable))]

    def faults(self, t):
        f = self.latched
        if self.t_cmd is None or t - self.t_cmd > self.cmd_timeout:
            f |= FAULT["CMD_TIMEOUT"]
        if self.e2e_pending:
            f |= FAULT["CMD_E2E"]
        return f

    # -- receive
    def handle(self, msg) -> None:
        import can  # noqa: F401  (msg is a can.Message)
        d = self.p.check(msg.arbitration_id, bytes(msg.data), extended=msg.is_extended_id,
                         remote=msg.is_remote_frame)
        t = self.clock()
        if not d.ok:
            if d.name is not None or d.error == "flags":
                self.rx_errors[d.error] = self.rx_errors.get(d.error, 0) + 1
                if d.name == "TCU_CoilCmd" or d.error == "crc":
                    self.rejected += 1
                    self.e2e_pending = True
            return
        s = d.signals
        if d.name == "TCU_CoilCmd":
            self.accepted += 1
            self.ack = d.counter
            self.duty = [s["Coil_DutyX"], s["Coil_DutyY"], s["Coil_DutyZ"]]
            self.enable = [bool(s["Coil_EnableX"]), bool(s["Coil_EnableY"]),
                           bool(s["Coil_EnableZ"])]
            self.t_cmd, self.t_off = t, t + s["Coil_OnTime"]
            self.history.append({"t": t - self.t0, "duty": self.duty, "enable": self.enable,
                                 "on_time": s["Coil_OnTime"], "counter": d.counter})
            self.answer(t)
        elif d.name == "TCU_Control":
            if s["Ctl_Command"] == 1:
                self.self_test_pass = True
            elif s["Ctl_Command"] == 2 and s["Ctl_Key"] == 0xA5:
                self.boot_count += 1
                self.t_cmd, self.latched = None, 0
            elif s["Ctl_Command"] == 3:
                self.latched = 0
        elif d.name == "WHL_VoltageCmd":
            self.wheel_v = [s["Whl_VoltX"] * s["Whl_EnableX"], s["Whl_VoltY"] * s["Whl_EnableY"],
                            s["Whl_VoltZ"] * s["Whl_EnableZ"]]

    # -- transmit
    def _send(self, name, signals, counter=None, *, dlc=None, arb_id=None, crc_flip=False,
              extended=False):
        import can
        fid, data = self.p.encode(name, signals, counter)
        data = bytearray(data)
        if crc_flip:
            data[0] ^= 0x5A
        if dlc is not None:
            data = data[:dlc]
        self.bus.send(can.Message(arbitration_id=arb_id if arb_id is not None else fid,
                                  data=bytes(data), is_extended_id=extended))

    def answer(self, t):
        self.last_answer = t
        self.answers += 1
        n = self.answers
        bad = self.inject != "none" and n > self.inject_after
        if self.inject == "silence" and bad:
            return
        if self.inject == "fault" and bad:
            self.latched |= FAULT["OVERCURRENT_X"]
        duty = self.coil_duty(t) if self.defect != "no_auto_stop" else self.duty
        cur = [self.full_current * x for x in duty]
        sts = {"Sts_AckCounter": self.ack, "Sts_State": 4 if self.latched else (1 if any(duty) else 0),
               "Sts_CoilActiveX": int(duty[0] != 0), "Sts_CoilActiveY": int(duty[1] != 0),
               "Sts_CoilActiveZ": int(duty[2] != 0), "Sts_SelfTestPass": int(self.self_test_pass),
               "Sts_Faults": self.faults(t), "Sts_CmdAccepted": self.accepted & 0xFF,
               "Sts_CmdRejected": self.rejected & 0xFF,
               "Sts_RemainOnTime": max(0.0, min(2.55, self.t_off - t)) if self.t_cmd else 0.0}
        self.last_status = sts
        self.e2e_pending = False
        ctr = None
        kw = {}
        if bad:
            if self.inject == "bad_crc":
                kw["crc_flip"] = True
            elif self.inject == "bad_dlc":
                kw["dlc"] = 6
            elif self.inject == "unknown_id":
                kw["arb_id"] = 0x2F0
            elif self.inject == "ext_id":
                kw["extended"] = True
            elif self.inject == "repeat":
                ctr = self.p.tx_ctr.get("TCU_Status", 0)  # same counter again and again
            elif self.inject == "stale":
                ctr = (self.p.tx_ctr.get("TCU_Status", 0) + 8) & 0xF  # counter jumps back
        self._send("TCU_Status", sts, ctr, **kw)
        # the current frame always honest: the firmware must not trust it alone
        self._send("TCU_CoilCurrent", {"Cur_X": cur[0], "Cur_Y": cur[1], "Cur_Z": cur[2]})
        self._send("WHL_Speed", {"Spd_X": 10.0 * self.wheel_v[0], "Spd_Y": 10.0 * self.wheel_v[1],
                                 "Spd_Z": 10.0 * self.wheel_v[2]})
        if t - self.last_slow >= 0.5:
            self.last_slow = t
            self._send("TCU_Thermal", {"Thm_TempX": 25.0 + 10 * abs(duty[0]),
                                       "Thm_TempY": 25.0 + 10 * abs(duty[1]),
                                       "Thm_TempZ": 25.0 + 10 * abs(duty[2]), "Thm_Supply": 28.0})
            self._send("TCU_Heartbeat", {"THb_State": 4 if self.latched else 0,
                                         "THb_BootCount": self.boot_count, "THb_FwVersion": 1,
                                         "THb_Uptime": t - self.t0})

    def poll(self, timeout=0.01):
        msg = self.bus.recv(timeout)
        if msg is not None:
            self.handle(msg)
        t = self.clock()
        if t - self.last_answer >= self.period:
            self.answer(t)
        return msg

    def summary(self):
        last = self.history[-1] if self.history else None
        return {"accepted": self.accepted, "rejected": self.rejected, "answers": self.answers,
                "rx_errors": self.rx_errors, "last_command": last,
                "commands": len(self.history), "inject": self.inject,
                "self_test_pass": self.self_test_pass, "boot_count": self.boot_count,
                "rx_malformed": getattr(self.bus, "rx_malformed", 0)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_bus_args(ap)
    ap.add_argument("--duration", type=float, default=0.0,
                    help="stop after this many seconds (default 0 = until SIGINT/SIGTERM)")
    ap.add_argument("--full-current", type=float, default=0.25,
                    help="[A] coil current at duty 1 (default 0.25)")
    ap.add_argument("--cmd-timeout", type=float, default=0.3,
                    help="[s] coils off this long after the last valid command (default 0.3)")
    ap.add_argument("--period", type=float, default=0.1,
                    help="[s] telemetry period when no command arrives (default 0.1)")
    ap.add_argument("--inject", choices=INJECT, default="none",
                    help="misbehave on the TCU_Status frames after --inject-after answers")
    ap.add_argument("--inject-after", type=int, default=5, help="good answers first (default 5)")
    ap.add_argument("--defect", choices=["no_auto_stop"], default=None,
                    help="emulate a broken unit (for checking the HIL runner)")
    ap.add_argument("--sleep-after-open", type=float, default=0.0,
                    help="[s] wait after opening an slcan port (Arduino-style adapters: 2)")
    args = ap.parse_args(argv)
    extra = {"sleep_after_open": args.sleep_after_open} if args.interface == "slcan" else {}
    bus = open_bus(args.interface, args.channel, args.bitrate, **extra)
    emu = TcuEmulator(bus, full_current=args.full_current, cmd_timeout=args.cmd_timeout,
                      inject=args.inject, inject_after=args.inject_after, defect=args.defect,
                      period=args.period)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    print(f"tcu_emulator: ready on {args.interface}:{args.channel}", file=sys.stderr, flush=True)
    t_end = time.monotonic() + args.duration if args.duration > 0 else None
    try:
        while not stop and (t_end is None or time.monotonic() < t_end):
            emu.poll(0.01)
    finally:
        print(json.dumps(emu.summary()), flush=True)
        bus.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
