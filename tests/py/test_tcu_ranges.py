"""The Python TCU emulator's protocol check refuses the same out-of-range frames as the C TCU
model (tests/unit/sim/test_tcu_model.c: test_every_out_of_range_field_refused uses these raw
values): one signal just outside its tcu.dbc range, valid CRC and counter."""
import cantools
import pytest
from conftest import ROOT

from hil.tcu_protocol import Protocol, e2e_crc

CASES = [("TCU_CoilCmd", "Coil_DutyX", 2001), ("TCU_CoilCmd", "Coil_DutyY", -2001),
         ("TCU_CoilCmd", "Coil_DutyZ", 2047), ("WHL_VoltageCmd", "Whl_VoltX", 30001),
         ("WHL_VoltageCmd", "Whl_VoltY", -30001), ("WHL_VoltageCmd", "Whl_VoltZ", 32767),
         ("TCU_Control", "Ctl_Command", 4), ("ADCS_Heartbeat", "AHb_Mode", 5)]


@pytest.mark.parametrize("msg_name,signal,raw", CASES)
def test_out_of_range_refused_by_the_emulator(msg_name, signal, raw):
    db = cantools.database.load_file(str(ROOT / "firmware/proto/tcu.dbc"))
    msg = db.get_message_by_name(msg_name)
    values = {s.name: 0 for s in msg.signals}
    values[signal] = raw
    counter = next(s.name for s in msg.signals if s.name.endswith("Counter"))
    values[counter] = 1
    data = bytearray(msg.encode(values, scaling=False, strict=False))
    p = Protocol()
    data[0] = e2e_crc(p.data_id[msg_name], bytes(data))
    d = p.check(msg.frame_id, bytes(data))
    assert not d.ok and d.error == "range", (signal, raw, d)
    # the DBC's own numbers say why: the scaled value is outside [minimum, maximum]
    sig = msg.get_signal_by_name(signal)
    v = raw * sig.scale + sig.offset
    assert not (sig.minimum <= v <= sig.maximum)
