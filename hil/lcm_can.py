"""The LCM-carried CAN frame (sim/lcmtypes/adcs_can_frame_t.lcm) for Python.

Uses the class lcm-gen made for the SIL build ($ADCS_LCM_PY, $ADCS_BUILD/gen/lcm/py or
build/gen/lcm/py) when it is there, otherwise runs lcm-gen once into a temporary directory.
"""
from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LCM_FILE = ROOT / "sim/lcmtypes/adcs_can_frame_t.lcm"
DEFAULT_CHANNEL = "CAN_TCU"
SENDER_ADCS, SENDER_TCU, SENDER_BRIDGE = 0, 1, 2

_cls = None


def _candidates():
    for env in ("ADCS_LCM_PY",):
        if os.environ.get(env):
            yield Path(os.environ[env])
    if os.environ.get("ADCS_BUILD"):
        yield Path(os.environ["ADCS_BUILD"]) / "gen/lcm/py"
    yield ROOT / "build/gen/lcm/py"


def _lcm_gen():
    exe = Path(sys.executable).parent / "lcm-gen"
    return str(exe) if exe.exists() else shutil.which("lcm-gen")


def can_frame_t():
    """The generated class adcs.can_frame_t."""
    global _cls
    if _cls is not None:
        return _cls
    path = None
    for d in _candidates():
        p = d / "adcs/can_frame_t.py"
        if p.exists():
            path = p
            break
    if path is None:
        gen = _lcm_gen()
        if gen is None:
            raise SystemExit("lcm-gen not found: cannot generate adcs_can_frame_t for Python")
        out = Path(tempfile.mkdtemp(prefix="adcs_lcm_"))
        subprocess.run([gen, "-p", "--ppath", str(out), str(LCM_FILE)], check=True)
        path = out / "adcs/can_frame_t.py"
    spec = importlib.util.spec_from_file_location("adcs_lcm_can_frame_t", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    _cls = mod.can_frame_t
    return _cls


def to_lcm(msg, sender=SENDER_BRIDGE, seq=0, t_us=None, run_id=0):
    """python-can Message -> adcs_can_frame_t.  run_id: the SIL run the frame is for (a
    lockstep run rejects, and fails on, a frame with another run's identifier)."""
    m = can_frame_t()()
    m.run_id = int(run_id)
    m.t_us = int(msg.timestamp * 1e6) if t_us is None else int(t_us)
    m.seq = seq
    m.sender = sender
    m.id = msg.arbitration_id
    m.extended = bool(msg.is_extended_id)
    m.rtr = bool(msg.is_remote_frame)
    m.error = bool(msg.is_error_frame)
    m.dlc = min(len(msg.data), 8) if not msg.is_remote_frame else msg.dlc
    m.data = bytes(msg.data[:8]).ljust(8, b"\0")
    return m


def from_lcm(m):
    """adcs_can_frame_t -> python-can Message (None if malformed)."""
    import can
    if not 0 <= m.dlc <= 8 or m.id < 0 or (not m.extended and m.id > 0x7FF):
        return None
    return can.Message(timestamp=m.t_us / 1e6, arbitration_id=m.id, is_extended_id=m.extended,
                       is_remote_frame=m.rtr, is_error_frame=m.error, dlc=m.dlc,
                       data=bytes(m.data[:m.dlc]) if not m.rtr else None)


class LcmBus:
    """A minimal python-can-like bus over the LCM CAN channel: send(), recv(timeout),
    shutdown().  Frames carrying this bus's own sender id are not delivered back.  run_id:
    stamped on sent frames; received frames of another run are dropped (rx_foreign)."""

    def __init__(self, channel=DEFAULT_CHANNEL, url=None, sender=SENDER_TCU, run_id=0):
        import lcm
        if "@" in channel:
            channel, url = channel.split("@", 1)
        try:
            self.lc = lcm.LCM(url) if url else lcm.LCM()
        except (RuntimeError, OSError) as e:
            raise SystemExit(f"cannot open LCM {url or '(default)'}: {e}") from e
        self.channel, self.sender = channel, sender
        self.seq = 0
        self.queue = []
        self.rx_errors = 0
        self.run_id, self.rx_foreign = int(run_id), 0
        self.cls = can_frame_t()
        self.sub = self.lc.subscribe(channel, self._on)
        self.t0 = None

    def _on(self, ch, data):
        try:
            m = self.cls.decode(data)
        except ValueError:
            self.rx_errors += 1
            return
        if m.run_id != self.run_id:
            self.rx_foreign += 1
            return
        if m.sender == self.sender:
            return
        msg = from_lcm(m)
        if msg is None:
            self.rx_errors += 1
            return
        self.queue.append(msg)

    def send(self, msg, timeout=None):
        import time
        m = to_lcm(msg, self.sender, self.seq, t_us=int(time.monotonic() * 1e6),
                   run_id=self.run_id)
        self.seq += 1
        self.lc.publish(self.channel, m.encode())

    def recv(self, timeout=None):
        import time
        t_end = time.monotonic() + (timeout or 0.0)
        while not self.queue:
            left = t_end - time.monotonic()
            if self.lc.handle_timeout(max(0, int(left * 1000))) <= 0 and left <= 0:
                break
            if time.monotonic() >= t_end and not self.queue:
                break
        return self.queue.pop(0) if self.queue else None

    def shutdown(self):
        self.lc.unsubscribe(self.sub)
