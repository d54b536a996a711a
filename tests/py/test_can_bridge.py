"""LCM-carried CAN frames <-> python-can, in one process over LCM's memq:// provider, and the
monitor's decoding of what crosses."""
import can
import lcm
import pytest

from hil import lcm_can
from hil.bridge import Bridge
from hil.monitor import describe
from hil.tcu_protocol import Protocol


@pytest.fixture()
def setup():
    lc = lcm.LCM("memq://")
    bus_bridge = can.Bus(interface="virtual", channel="br", receive_own_messages=False)
    bus_tool = can.Bus(interface="virtual", channel="br", receive_own_messages=False)
    br = Bridge(lc, bus_bridge)
    yield lc, br, bus_tool
    bus_bridge.shutdown()
    bus_tool.shutdown()


def test_lcm_frame_reaches_the_can_bus(setup):
    lc, br, tool = setup
    p = Protocol()
    fid, data = p.encode("TCU_CoilCmd", {"Coil_DutyX": 0.25, "Coil_EnableX": 1,
                                          "Coil_OnTime": 0.05})
    m = lcm_can.can_frame_t()()
    m.t_us, m.seq, m.sender, m.id = 1_000_000, 0, lcm_can.SENDER_ADCS, fid
    m.extended = m.rtr = m.error = False
    m.dlc, m.data = 8, data
    lc.publish("CAN_TCU", m.encode())
    br.step(10)
    got = tool.recv(1.0)
    assert got is not None and got.arbitration_id == fid and bytes(got.data) == data
    rec = describe(Protocol(), got.arbitration_id, got.data)
    assert rec["ok"] and rec["name"] == "TCU_CoilCmd"
    assert rec["signals"]["Coil_DutyX"] == pytest.approx(0.25, abs=0.00025)


def test_can_frame_reaches_lcm_and_is_not_echoed(setup):
    lc, br, tool = setup
    got = []
    lc.subscribe("CAN_TCU", lambda ch, data: got.append(lcm_can.can_frame_t().decode(data)))
    tool.send(can.Message(arbitration_id=0x201, data=bytes(range(8)), is_extended_id=False))
    for _ in range(5):
        br.step(10)
    assert len(got) == 1
    assert got[0].id == 0x201 and got[0].sender == lcm_can.SENDER_BRIDGE and got[0].dlc == 8
    assert bytes(got[0].data) == bytes(range(8))
    assert br.to_can == 0  # the bridge's own LCM message did not come back onto the bus
    assert tool.recv(0.05) is None


def test_malformed_lcm_frame_dropped(setup):
    lc, br, tool = setup
    m = lcm_can.can_frame_t()()
    m.id, m.dlc, m.data, m.sender = 0x900, 8, bytes(8), lcm_can.SENDER_ADCS  # > 11 bits
    lc.publish("CAN_TCU", m.encode())
    lc.publish("CAN_TCU", b"not an lcm message")
    br.step(10)
    br.step(10)
    assert br.dropped == 2 and tool.recv(0.05) is None
