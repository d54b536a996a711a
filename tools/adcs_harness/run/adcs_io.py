"""The firmware cycle's I/O contract for the Python tools, read from the build.

firmware/hal/adcs_io.h defines the sensor sample, the cycle output, the input-valid bits and
the modes once (X-macro tables); the build compiles tools/c/adcs_io_dump.c against it and writes
BUILD/gen/adcs_io.json.  This module turns that into what the tools need: mode names, bit
values, and each record's packed (PIL) layout as a struct format with flattened field names
(`mag_B[0]`, ...), with pack/unpack.  Nothing here lists a field or a mode by hand.
"""
import json
import struct
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


class IoContractError(Exception):
    """The contract file is missing or unreadable (the message says what to build)."""


class Record:
    """One record of the contract, packed as the PIL records are (little-endian, no padding,
    table order, then the trailer)."""

    def __init__(self, name, desc):
        self.name = name
        self.c_type = desc["c_type"]
        self.fields = desc["fields"]
        self.trailer = desc.get("trailer", [])
        self.names = []
        self.float_names, self.int_names = [], []
        fmt = "<"
        for f in self.fields:
            elems = [f["name"]] if f["n"] == 1 else [f"{f['name']}[{k}]" for k in range(f["n"])]
            self.names += elems
            (self.float_names if f["float"] else self.int_names).extend(elems)
            fmt += f["fmt"] * f["n"]
        for t in self.trailer:
            self.names.append(t["name"])
            self.int_names.append(t["name"])
            fmt += t["fmt"]
        self.fmt = fmt
        self.size = struct.calcsize(fmt)
        if self.size != desc["packed_bytes"]:
            raise IoContractError(f"{name}: struct format {fmt} is {self.size} bytes, the C "
                                  f"record {desc['packed_bytes']}")

    def elements(self, field):
        """Flattened names of one field's elements."""
        for f in self.fields:
            if f["name"] == field:
                return [field] if f["n"] == 1 else [f"{field}[{k}]" for k in range(f["n"])]
        raise KeyError(field)

    def pack(self, values: dict) -> bytes:
        """values: flattened names; a missing one is 0."""
        return struct.pack(self.fmt, *(values.get(n, 0) for n in self.names))

    def unpack(self, data: bytes, offset=0) -> dict:
        return dict(zip(self.names, struct.unpack_from(self.fmt, data, offset)))

    def unpack_all(self, data: bytes):
        if len(data) % self.size:
            raise ValueError(f"{len(data)} bytes is not a whole number of {self.size}-byte "
                             f"{self.name} records")
        return [self.unpack(data, i) for i in range(0, len(data), self.size)]


class IoContract:
    def __init__(self, desc, path):
        self.path = path
        self.in_bits = dict(desc["in_bits"])
        self.modes = {m["value"]: m["name"] for m in desc["modes"]}
        self.mode_names = [self.modes[v] for v in sorted(self.modes)]
        self.sensor_input = Record("sensor_input", desc["records"]["sensor_input"])
        self.cycle_output = Record("cycle_output", desc["records"]["cycle_output"])

    def mode_name(self, value):
        return self.modes.get(value, value)


def contract_path(build=None) -> Path:
    return Path(build or ROOT / "build") / "gen" / "adcs_io.json"


def load(build=None) -> IoContract:
    path = contract_path(build)
    try:
        desc = json.loads(path.read_text())
        return IoContract(desc, path)
    except FileNotFoundError:
        raise IoContractError(f"{path} not found (built by make from firmware/hal/adcs_io.h; "
                              f"run make, or make BUILD=... {path})") from None
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise IoContractError(f"{path}: unreadable I/O contract ({e})") from None
