"""The TCU protocol on top of cantools: firmware/proto/tcu.dbc plus the E2E layer.

Every frame: byte 0 = CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over the
message's E2E_DataID (low byte, high byte) and bytes 1..7; byte 1 low nibble = 4-bit
rolling counter.  Used by the emulator, monitor, bridge and HIL runner alike.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import cantools

ROOT = Path(__file__).resolve().parents[1]
DBC_PATH = Path(os.environ.get("ADCS_TCU_DBC", ROOT / "firmware/proto/tcu.dbc"))

# Sts_Faults bits (tcu.dbc comment)
FAULT_BITS = ["OVERCURRENT_X", "OVERCURRENT_Y", "OVERCURRENT_Z", "OVERTEMP", "UNDERVOLTAGE",
              "OVERVOLTAGE", "CMD_TIMEOUT", "CMD_E2E", "SELF_TEST", "BRIDGE", "WATCHDOG",
              "WHEEL_DRIVER"]
FAULT = {name: 1 << i for i, name in enumerate(FAULT_BITS)}
LINK_FAULT_BITS = ["TLM_TIMEOUT", "UNIT_FAULT", "BAD_CMD", "RX_ERROR", "NO_ACK", "HB_TIMEOUT",
                   "NOT_ALIVE"]


def load_db(path: Path | str = DBC_PATH):
    try:
        return cantools.database.load_file(str(path))
    except (OSError, cantools.database.UnsupportedDatabaseFormatError) as e:
        raise SystemExit(f"cannot load DBC {path}: {e}") from e


def crc8_j1850(data: bytes) -> int:
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def e2e_crc(data_id: int, data: bytes) -> int:
    return crc8_j1850(bytes([data_id & 0xFF, data_id >> 8]) + bytes(data[1:8]))


def fault_names(bits: int, names=FAULT_BITS) -> list[str]:
    return [n for i, n in enumerate(names) if bits >> i & 1]


@dataclass
class Decoded:
    name: str | None          # message name, None for an unknown identifier
    ok: bool                  # passed every check
    error: str | None         # "unknown_id" | "flags" | "dlc" | "crc" | "range" | "repeated" | "stale"
    counter: int | None = None
    signals: dict = field(default_factory=dict)


class Protocol:
    """Encoder/decoder with per-message counters (tx) and counter tracking (rx)."""

    def __init__(self, db=None, max_counter_delta: int = 3):
        self.db = db or load_db()
        self.max_delta = max_counter_delta
        self.tx_ctr: dict[str, int] = {}
        self.rx_ctr: dict[str, int] = {}
        self.data_id = {m.name: m.dbc.attributes["E2E_DataID"].value for m in self.db.messages}

    def message(self, name_or_id):
        if isinstance(name_or_id, int):
            return self.db.get_message_by_frame_id(name_or_id)
        return self.db.get_message_by_name(name_or_id)

    def encode(self, name: str, signals: dict, counter: int | None = None) -> tuple[int, bytes]:
        """Physical values -> (id, 8 bytes) with counter and CRC; missing signals are 0.
        Values are clipped to the DBC range (the sender's job, as in the firmware)."""
        msg = self.message(name)
        full = {}
        for s in msg.signals:
            v = signals.get(s.name, 0)
            if s.minimum is not None and s.maximum is not None and not isinstance(v, str):
                v = min(max(v, s.minimum), s.maximum)
            full[s.name] = v
        if counter is None:
            counter = self.tx_ctr.get(name, 0)
            self.tx_ctr[name] = (counter + 1) & 0xF
        full[msg.signals[0].name] = 0
        full[msg.signals[1].name] = counter & 0xF
        data = bytearray(msg.encode(full, scaling=True, strict=False))
        data[0] = e2e_crc(self.data_id[name], data)
        return msg.frame_id, bytes(data)

    def check(self, arbitration_id: int, data: bytes, *, extended=False, remote=False,
              track=True) -> Decoded:
        """Decode and check one frame the way the firmware does."""
        if extended or remote:
            return Decoded(None, False, "flags")
        try:
            msg = self.db.get_message_by_frame_id(arbitration_id)
        except KeyError:
            return Decoded(None, False, "unknown_id")
        if len(data) != msg.length:
            return Decoded(msg.name, False, "dlc")
        if data[0] != e2e_crc(self.data_id[msg.name], data):
            return Decoded(msg.name, False, "crc")
        sig = msg.decode(bytes(data), decode_choices=False, scaling=True)
        ctr = data[1] & 0xF
        for s in msg.signals:
            if s.minimum is not None and not (s.minimum - 1e-9 <= sig[s.name] <= s.maximum + 1e-9):
                return Decoded(msg.name, False, "range", ctr, sig)
        if track:
            last = self.rx_ctr.get(msg.name)
            if last is not None:
                delta = (ctr - last) & 0xF
                if delta == 0:
                    return Decoded(msg.name, False, "repeated", ctr, sig)
                if delta > self.max_delta:
                    self.rx_ctr[msg.name] = ctr  # resynchronise, data not used
                    return Decoded(msg.name, False, "stale", ctr, sig)
            self.rx_ctr[msg.name] = ctr
        return Decoded(msg.name, True, None, ctr, sig)


class TolerantBus:
    """A python-can bus whose recv() survives malformed input from the device: python-can's
    slcan reader raises ValueError/IndexError on a line it cannot parse (a garbled byte on a
    serial line), after it has consumed that line.  Here such a line is counted in
    rx_malformed (the last reason in last_error) and recv goes on until its timeout; every
    other call goes to the wrapped bus."""

    def __init__(self, bus):
        self._bus = bus
        self.rx_malformed = 0
        self.last_error = None

    def recv(self, timeout=None):
        t_end = None if timeout is None else time.monotonic() + timeout
        while True:
            left = None if t_end is None else max(0.0, t_end - time.monotonic())
            try:
                return self._bus.recv(left)
            except (ValueError, IndexError) as e:
                self.rx_malformed += 1
                self.last_error = f"{type(e).__name__}: {e}"
                if t_end is not None and time.monotonic() >= t_end:
                    return None

    def __getattr__(self, name):
        return getattr(self._bus, name)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._bus.shutdown()
        return False


def open_bus(interface: str, channel: str, bitrate: int | None = None, **kw):
    """python-can bus from CLI options, with a clear message when it cannot be opened.
    interface "lcm" is the SIL's LCM-carried CAN channel (channel = CHANNEL[@lcm-url])."""
    import can
    if interface == "lcm":
        try:
            from hil.lcm_can import LcmBus
        except ImportError:
            from lcm_can import LcmBus
        return LcmBus(channel or "CAN_TCU", sender=kw.get("sender", 1),
                      run_id=kw.get("run_id", 0))
    opts = dict(kw)
    if bitrate and interface not in ("virtual",):
        opts["bitrate"] = bitrate
    if interface == "slcan":
        opts.setdefault("sleep_after_open", 0.0)  # a pty or a ready adapter needs no wait
    try:
        return TolerantBus(can.Bus(interface=interface, channel=channel, **opts))
    except (can.CanError, OSError, ValueError, ImportError) as e:
        raise SystemExit(f"cannot open CAN bus {interface}:{channel}: {e}") from e


def add_bus_args(ap, default_interface="virtual", default_channel="tcu"):
    ap.add_argument("--interface", "-i", default=default_interface,
                    help="python-can interface: slcan, socketcan, virtual, pcan, ..., or lcm "
                         "(the SIL's LCM CAN channel, channel CAN_TCU[@url]) "
                         f"(default {default_interface})")
    ap.add_argument("--channel", "-c", default=default_channel,
                    help="channel: /dev/ttyACM0 or a pty for slcan, vcan0/can0 for socketcan "
                         f"(default {default_channel})")
    ap.add_argument("--bitrate", "-b", type=int, default=500000,
                    help="CAN bitrate in bit/s (default 500000, the DBC's Baudrate)")
