"""tcu.dbc as the single source of truth: layout rules, golden vectors (cantools), the CRC
against its published check value, generated C identical to what the DBC gives."""
import json
import os
import subprocess
import sys

import cantools
import pytest
from conftest import BUILD, ROOT

from hil.tcu_protocol import Protocol, crc8_j1850, e2e_crc

DBC = ROOT / "firmware/proto/tcu.dbc"
GOLDEN = ROOT / "tests/golden/can_vectors.json"


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC))


def test_crc_check_value():
    # CRC-8/SAE-J1850 catalogue check value over "123456789"
    assert crc8_j1850(b"123456789") == 0x4B


def test_layout_rules(db):
    ids = [m.frame_id for m in db.messages]
    assert len(set(ids)) == len(ids)
    dids = [m.dbc.attributes["E2E_DataID"].value for m in db.messages]
    assert len(set(dids)) == len(dids) and all(d > 0 for d in dids)
    for m in db.messages:
        assert m.frame_id <= 0x7FF and not m.is_extended_frame, m.name
        assert m.length == 8, m.name
        crc, ctr = m.signals[0], m.signals[1]
        assert crc.name.endswith("_CRC") and crc.start == 0 and crc.length == 8
        assert ctr.name.endswith("_Counter") and ctr.start == 8 and ctr.length == 4
        assert sum(s.length for s in m.signals) <= 64
        for s in m.signals:
            assert s.byte_order == "little_endian"
            assert s.minimum is not None and s.maximum is not None, s.name
    # commands from the ADCS have lower IDs (higher priority) than telemetry
    adcs = [m.frame_id for m in db.messages if m.senders == ["ADCS"]]
    tcu = [m.frame_id for m in db.messages if m.senders == ["TCU"]]
    assert max(adcs) < min(tcu)
    assert db.dbc.attributes["Baudrate"].value == 500000


def test_signal_ranges_fit_their_bits(db):
    for m in db.messages:
        for s in m.signals:
            lo_raw = -(1 << (s.length - 1)) if s.is_signed else 0
            hi_raw = (1 << (s.length - 1)) - 1 if s.is_signed else (1 << s.length) - 1
            assert s.minimum >= lo_raw * s.scale + s.offset - 1e-9, s.name
            assert s.maximum <= hi_raw * s.scale + s.offset + 1e-9, s.name


def test_golden_json_is_what_cantools_gives():
    r = subprocess.run([sys.executable, str(ROOT / "tools/adcs_harness/golden/gen_can.py"), "--check-json"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr


def test_golden_vectors_decode_and_crc(db):
    doc = json.loads(GOLDEN.read_text())
    assert len(doc["vectors"]) == 8 * len(db.messages)
    p = Protocol(db)
    for v in doc["vectors"]:
        data = bytes.fromhex(v["data"])
        assert data[0] == e2e_crc(v["data_id"], data)
        d = p.check(v["id"], data, track=False)
        assert d.ok and d.name == v["message"] and d.counter == v["counter"]
        msg = db.get_message_by_name(v["message"])
        for s in msg.signals[2:]:
            # physical value back within half an LSB of what was asked
            assert d.signals[s.name] == pytest.approx(v["signals"][s.name], abs=s.scale / 2 + 1e-9)
        # and the protocol module's encoder gives the same bytes
        fid, enc = p.encode(v["message"], v["signals"], v["counter"])
        assert fid == v["id"] and enc == data


def test_protocol_checks(db):
    p = Protocol(db)
    fid, data = p.encode("TCU_Status", {"Sts_Faults": 3})
    assert p.check(fid, data).ok
    assert p.check(fid, data).error == "repeated"
    assert p.check(fid, data[:7]).error == "dlc"
    assert p.check(0x7AB, data).error == "unknown_id"
    assert p.check(0x202, data).error == "crc"  # same bytes under another message's ID
    assert p.check(fid, data, extended=True).error == "flags"
    _, far = p.encode("TCU_Status", {}, counter=(data[1] + 9) & 0xF)
    assert p.check(fid, far).error == "stale"


def test_checked_in_c_codec_matches_dbc(tmp_path):
    """Regenerates the C codecs from the DBC (mk/can.mk rule) and diffs the checked-in ones."""
    r = subprocess.run(["make", "--no-print-directory", f"BUILD={tmp_path}", "_can-gen-check"],
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
