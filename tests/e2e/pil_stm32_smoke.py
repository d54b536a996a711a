#!/usr/bin/env python3
"""Smoke test of the closed-loop PIL flight image on an emulated STM32F405.

Starts `qemu-system-arm -M netduinoplus2 -icount shift=0,sleep=off` on
build/arm-m4f/adcs_flight_stm32f4_pil.elf with USART1 (first -serial: the PIL frames) and
USART2 (second -serial: SLCAN CAN frames) on two unix sockets this script listens on, then:
  - reads BOOT (power-on, HSI fallback, no bxCAN, params accepted);
  - sends --samples constant SAMPLEs (|B| ~ 29 uT, small rates, MAG|GYRO) and checks one
    ANSWER then one STATS per SAMPLE, same seq, the output echoing the sample's seq;
  - once announces two CAN frames it wrote to USART2 first (STATS: no shortfall, no SLCAN
    error), once injects a garbled SAMPLE (STATS.frames_bad grows, the next one is answered);
  - sets the test hook PIL_LINK_VALID_HANG: the board answers, stops kicking, the TIM3
    supervisor resets it through SYSRESETREQ and a new BOOT says reset_cause = watchdog;
    one more SAMPLE is answered after that reset.
Every wait is bounded (generous timeouts, no timing assertions).  Exit 0 on success.
"""
import argparse
import os
import select
import socket
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
from adcs_harness.run import adcs_io  # noqa: E402

SOF = b"\xA5\x5A"
SAMPLE, ANSWER, BOOT, STATS = 1, 2, 3, 4
BOOT_MAGIC = 0x53434441
VALID_HANG = 0x80000000
STATS_NAMES = ("cycle_insns", "stack_used", "overruns", "frames_bad", "junk_bytes", "seq_gaps",
               "slcan_errors", "can_wait_short")
RESET_CAUSES = {0: "power", 1: "watchdog", 2: "software", 3: "other"}


def crc16(data, crc=0xFFFF):
    """CRC-16/CCITT-FALSE (proto/pil_frame.h)."""
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


assert crc16(b"123456789") == 0x29B1


def frame(ftype, seq, payload):
    body = struct.pack("<BIH", ftype, seq, len(payload)) + payload
    return SOF + body + struct.pack("<H", crc16(body))


class Decoder:
    """Host side of the framing: the lengths the host accepts (pil_link_len_host_rx)."""

    def __init__(self, lens):
        self.lens, self.buf, self.bad = lens, bytearray(), 0

    def feed(self, data):
        self.buf += data
        out = []
        while True:
            k = self.buf.find(SOF)
            if k < 0:
                del self.buf[:max(0, len(self.buf) - 1)]
                return out
            del self.buf[:k]
            if len(self.buf) < 9:
                return out
            ftype, seq, n = struct.unpack_from("<BIH", self.buf, 2)
            if self.lens.get(ftype) != n:
                self.bad += 1
                del self.buf[:1]
                continue
            if len(self.buf) < 11 + n:
                return out
            (crc,) = struct.unpack_from("<H", self.buf, 9 + n)
            if crc != crc16(self.buf[2:9 + n]):
                self.bad += 1
                del self.buf[:1]
                continue
            out.append((ftype, seq, bytes(self.buf[9:9 + n])))
            del self.buf[:11 + n]


class Link:
    def __init__(self, s1, s2, lens):
        self.s1, self.s2 = s1, s2
        self.dec = Decoder(lens)
        self.frames = []
        self.can_lines = bytearray()

    def pump(self, timeout):
        r, _, _ = select.select([self.s1, self.s2], [], [], timeout)
        for s in r:
            data = s.recv(65536)
            if not data:
                raise RuntimeError("QEMU closed a serial socket")
            if s is self.s1:
                self.frames += self.dec.feed(data)
            else:
                self.can_lines += data

    def expect(self, ftype, seq=None, timeout=60.0):
        end = time.monotonic() + timeout
        while True:
            for i, (t, s, p) in enumerate(self.frames):
                if t == ftype and (seq is None or s == seq):
                    del self.frames[:i + 1]
                    return s, p
            left = end - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"no frame type {ftype} seq {seq} within {timeout} s "
                                   f"(pending: {[(t, s) for t, s, _ in self.frames]})")
            self.pump(min(left, 1.0))


def unpack_boot(p):
    magic, core_hz, pll, can_hw, st, cause, pidx, _ = struct.unpack("<IIBBbBHH", p)
    return dict(magic=magic, core_hz=core_hz, pll_locked=pll, can_hw=can_hw, init_status=st,
                reset_cause=RESET_CAUSES.get(cause, cause), param_index=pidx)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--elf", default=None, help="default BUILD/arm-m4f/adcs_flight_stm32f4_pil.elf")
    ap.add_argument("--samples", type=int, default=50)
    ap.add_argument("--timeout", type=float, default=60.0, help="[s] bound of every wait")
    ap.add_argument("--qemu", default="qemu-system-arm")
    args = ap.parse_args()
    elf = Path(args.elf or Path(args.build) / "arm-m4f/adcs_flight_stm32f4_pil.elf")
    if not elf.exists():
        sys.exit(f"{elf} not built (make {elf})")
    io = adcs_io.load(args.build)
    rin, rout = io.sensor_input, io.cycle_output
    lens = {ANSWER: rout.size + 2, STATS: 32, BOOT: 16}

    with tempfile.TemporaryDirectory(prefix="pil_stm32_") as tmp:
        paths = [os.path.join(tmp, f"usart{k}.sock") for k in (1, 2)]
        listeners = []
        for p in paths:
            ls = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            ls.bind(p)
            ls.listen(1)
            ls.settimeout(args.timeout)
            listeners.append(ls)
        # serial_hd(0) is USART1, serial_hd(1) USART2 (hw/arm/stm32f405_soc.c): -serial order.
        cmd = [args.qemu, "-M", "netduinoplus2", "-nographic", "-monitor", "none",
               "-icount", "shift=0,sleep=off", "-kernel", str(elf),
               "-chardev", f"socket,id=u1,path={paths[0]}", "-serial", "chardev:u1",
               "-chardev", f"socket,id=u2,path={paths[1]}", "-serial", "chardev:u2"]
        qemu = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT)
        try:
            s1, _ = listeners[0].accept()
            s2, _ = listeners[1].accept()
            link = Link(s1, s2, lens)
            return run(link, args, rin, rout)
        finally:
            qemu.kill()
            out, _ = qemu.communicate(timeout=30)
            if out:
                print("qemu:", out.decode(errors="replace").strip()[-2000:])


def run(link, args, rin, rout):
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)
            print("FAIL:", what)

    _, p = link.expect(BOOT, timeout=args.timeout)
    boot = unpack_boot(p)
    print("BOOT:", boot)
    check(boot["magic"] == BOOT_MAGIC, "BOOT magic")
    check(boot["reset_cause"] == "power", "first BOOT: power-on")
    check(boot["init_status"] == 0 and boot["param_index"] == 0xFFFF, "default parameters accepted")
    check(boot["core_hz"] in (16000000, 168000000), "core clock reported")

    valid = adcs_io.load(args.build).in_bits
    mag = (2.0e-5, -1.5e-5, 1.5e-5)   # |B| = 2.9e-5 T
    gyro = (1.0e-3, -2.0e-3, 5.0e-4)  # rad/s

    def sample(seq, bits, can_before=0):
        v = {"seq": seq, "t_us": seq * 100000, "valid": bits}
        for k in range(3):
            v[f"mag_B[{k}]"] = mag[k]
            v[f"gyro_B[{k}]"] = gyro[k]
        v["att_q_BO[0]"] = 1.0
        return frame(SAMPLE, seq, rin.pack(v) + struct.pack("<H", can_before))

    def cycle(seq, bits, can_before=0, pre=b""):
        if pre:
            link.s1.sendall(pre)
        link.s1.sendall(sample(seq, bits, can_before))
        _, a = link.expect(ANSWER, seq, args.timeout)
        out = rout.unpack(a)
        (can_sent,) = struct.unpack_from("<H", a, rout.size)
        _, s = link.expect(STATS, seq, args.timeout)
        st = dict(zip(STATS_NAMES, struct.unpack("<8I", s)))
        check(out["seq"] == seq, f"ANSWER {seq} echoes the sample's seq (got {out['seq']})")
        check(out["insns"] == st["cycle_insns"], f"ANSWER {seq} and STATS agree on the instruction count")
        return out, can_sent, st

    bits = valid["MAG"] | valid["GYRO"]
    insns, last = [], None
    for seq in range(1, args.samples + 1):
        pre, can_before = b"", 0
        if seq == args.samples // 2:  # a garbled SAMPLE first (bad CRC): dropped, counted
            g = bytearray(sample(seq, bits))
            g[20] ^= 0xFF
            pre = bytes(g)
        if seq == args.samples // 3:  # two CAN frames from the "TCU", announced in the SAMPLE
            link.s2.sendall(b"t2018A1B2C3D4E5F60718\rt20380011223344556677\r")
            can_before = 2
        out, can_sent, st = cycle(seq, bits, can_before, pre)
        insns.append(st["cycle_insns"])
        if seq == args.samples // 2:
            check(st["frames_bad"] >= 1, "garbled SAMPLE counted in frames_bad")
            print(f"garbled frame: frames_bad {st['frames_bad']}, junk_bytes {st['junk_bytes']}, "
                  f"next SAMPLE answered")
        if seq == args.samples // 3:
            check(st["can_wait_short"] == 0 and st["slcan_errors"] == 0, "announced CAN frames arrived")
        last = (out, can_sent, st)
    out, can_sent, st = last
    print(f"{args.samples} cycles: mode {out['mode']}, valid {out['valid']}, faults 0x{out['faults']:x}, "
          f"CAN frames sent in the last cycle {can_sent}")
    print(f"instructions per cycle: min {min(insns)}, max {max(insns)}, mean {sum(insns) / len(insns):.0f}, "
          f"distinct {sorted(set(insns))}")
    print("STATS:", st)
    check(st["seq_gaps"] == 0, "no sequence gaps")
    check(st["can_wait_short"] == 0, "no CAN wait shortfall")
    check(0 < st["stack_used"] <= 8192, "stack high-water mark within the 8 KiB stack")
    check(all(n > 0 for n in insns), "instruction counts measured")

    # Reset path: the hook makes the board stop kicking after this answer.
    seq = args.samples + 1
    cycle(seq, bits | VALID_HANG)
    _, p = link.expect(BOOT, timeout=args.timeout)
    boot2 = unpack_boot(p)
    print("BOOT after the hang:", boot2)
    check(boot2["reset_cause"] == "watchdog", "supervisor reset reported as watchdog")
    out, _, st = cycle(seq + 1, bits)
    check(st["frames_bad"] == 0 and st["seq_gaps"] == 0, "counters start again after the reset")
    print(f"after the reset: SAMPLE {seq + 1} answered, cycle_insns {st['cycle_insns']}")
    print(f"SLCAN text the board wrote to USART2: {len(link.can_lines)} bytes")
    if failures:
        print(f"pil_stm32_smoke: {len(failures)} check(s) failed")
        return 1
    print("pil_stm32_smoke: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
