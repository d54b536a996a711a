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


def _frame(run_id, fid=0x101):
    m = lcm_can.can_frame_t()()
    m.run_id, m.t_us, m.seq, m.sender, m.id = run_id, 0, 0, lcm_can.SENDER_ADCS, fid
    m.extended = m.rtr = m.error = False
    m.dlc, m.data = 8, bytes(8)
    return m.encode()


def test_bridge_joins_one_run_only():
    """--run-id N: only run N's frames reach CAN, and frames from CAN carry N (the SIL run
    rejects, and fails on, frames of another run)."""
    lc = lcm.LCM("memq://")
    a = can.Bus(interface="virtual", channel="rid", receive_own_messages=False)
    tool = can.Bus(interface="virtual", channel="rid", receive_own_messages=False)
    try:
        br = Bridge(lc, a, run_id=5)
        got = []
        lc.subscribe("CAN_TCU", lambda ch, d: got.append(lcm_can.can_frame_t().decode(d)))
        lc.publish("CAN_TCU", _frame(6, 0x102))
        lc.publish("CAN_TCU", _frame(5, 0x101))
        tool.send(can.Message(arbitration_id=0x201, data=bytes(8), is_extended_id=False))
        for _ in range(5):
            br.step(10)
        rx = tool.recv(1.0)
        assert rx is not None and rx.arbitration_id == 0x101 and tool.recv(0.05) is None
        assert br.foreign == 1 and br.to_can == 1
        mine = [m for m in got if m.sender == lcm_can.SENDER_BRIDGE]
        assert len(mine) == 1 and mine[0].run_id == 5
    finally:
        a.shutdown()
        tool.shutdown()


def test_lcm_bus_stamps_and_checks_its_run_id():
    bus = lcm_can.LcmBus("CAN_TCU@memq://", sender=lcm_can.SENDER_TCU, run_id=9)
    try:
        got = []
        bus.lc.subscribe("CAN_TCU", lambda ch, d: got.append(lcm_can.can_frame_t().decode(d)))
        bus.lc.publish("CAN_TCU", _frame(8))
        bus.lc.publish("CAN_TCU", _frame(9, 0x103))
        bus.send(can.Message(arbitration_id=0x300, data=bytes(8), is_extended_id=False))
        rx = bus.recv(0.5)
        assert rx is not None and rx.arbitration_id == 0x103 and bus.rx_foreign == 1
        while bus.lc.handle_timeout(10) > 0:  # the bus's own frame, queued behind
            pass
        assert [m.run_id for m in got if m.sender == lcm_can.SENDER_TCU] == [9]
    finally:
        bus.shutdown()
