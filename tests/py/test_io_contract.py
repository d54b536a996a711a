"""The cycle's I/O contract (firmware/hal/adcs_io.h) reaches the Python side whole: the
records the C code packs decode, field by field, to the values C put in, through the reader
generated from the same tables (tools/adcs_harness/run/adcs_io.py over build/gen/adcs_io.json).  The C side
of the round trips (LCM, PIL records) is tests/unit/sim/test_io_contract.c; the CAN-carried
fields are tests/py/test_io_contract_can.py's."""
import json
import struct
import subprocess

import pytest
from conftest import BUILD, ROOT

from adcs_harness.run import adcs_io

DUMP = BUILD / "host" / "tools" / "adcs_io_dump"
IO = adcs_io.load(BUILD)


def pattern(rec):
    """What adcs_io_dump --pattern puts in element k of field i (its docstring's formula)."""
    want = {}
    fields = rec.fields + [dict(name=t["name"], n=1, esize=4, float=False) for t in rec.trailer]
    for i, f in enumerate(fields):
        names = [f["name"]] if f["n"] == 1 else [f"{f['name']}[{k}]" for k in range(f["n"])]
        for k, name in enumerate(names):
            if f["float"]:
                want[name] = float(i + 1) + (k + 1) * 0.125
            else:
                want[name] = sum(((8 * i + 2 * k + b + 1) & 0xFF) << (8 * b)
                                 for b in range(f["esize"]))
    return want


@pytest.mark.parametrize("which", ["sensor_input", "cycle_output"])
def test_python_reader_decodes_every_field_c_packed(tmp_path, which):
    subprocess.run([str(DUMP), "--pattern", str(tmp_path)], check=True)
    rec = getattr(IO, which)
    data = (tmp_path / f"{which}.bin").read_bytes()
    assert len(data) == rec.size
    got = rec.unpack(data)
    assert got == pattern(rec)
    assert rec.pack(got) == data  # and back, byte for byte


def test_layout_agrees_with_the_c_struct_and_the_lcm_types():
    desc = json.loads(adcs_io.contract_path(BUILD).read_text())
    for key, lcm_file in (("sensor_input", "adcs_sensor_sample_t.lcm"),
                          ("cycle_output", "adcs_cycle_output_t.lcm")):
        r = desc["records"][key]
        end = 0
        for f in r["fields"]:  # table order is struct order, nothing overlaps
            assert f["offset"] >= end and f["size"] == f["n"] * f["esize"], f
            end = f["offset"] + f["size"]
        assert end <= r["c_size"]
        lcm_text = (ROOT / "sim" / "lcmtypes" / lcm_file).read_text()
        for f in r["fields"]:  # every field travels over LCM under its own name
            assert f" {f['name']}" in lcm_text, (lcm_file, f["name"])


def test_modes_and_bits_match_the_dbc_and_are_consistent():
    import cantools
    db = cantools.database.load_file(str(ROOT / "firmware" / "proto" / "tcu.dbc"))
    sig = db.get_message_by_name("ADCS_Heartbeat").get_signal_by_name("AHb_Mode")
    assert {int(v): str(n) for v, n in sig.choices.items()} == IO.modes
    assert sorted(IO.modes) == list(range(len(IO.modes)))
    bits = list(IO.in_bits.values())
    assert all(b & (b - 1) == 0 for b in bits) and len(set(bits)) == len(bits)


def test_missing_contract_is_a_clear_error(tmp_path):
    with pytest.raises(adcs_io.IoContractError, match="not found"):
        adcs_io.load(tmp_path)
    (tmp_path / "gen").mkdir()
    (tmp_path / "gen" / "adcs_io.json").write_text("{")
    with pytest.raises(adcs_io.IoContractError, match="unreadable"):
        adcs_io.load(tmp_path)


def test_struct_format_sizes():
    assert struct.calcsize(IO.sensor_input.fmt) == IO.sensor_input.size
    assert struct.calcsize(IO.cycle_output.fmt) == IO.cycle_output.size
