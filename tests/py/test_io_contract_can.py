"""The cycle's I/O contract (firmware/hal/adcs_io.h) through the CAN transport of the SIL's
--can path: the TCU port (firmware/app/adcs_tcu.c over the link manager and the tcu.dbc codec,
the same code a board runs in adcs_app_step_hal) through the host adapter
firmware/bsp/host/can_tcu_port.c, run by tools/c/adcs_io_can.c over an in-memory CAN backend.
cantools on firmware/proto/tcu.dbc is the independent codec on this side (E2E counter and CRC
from hil/tcu_protocol.py): it decodes the frames the port sends and encodes the telemetry the
port reads.

Which record fields ride on CAN is measured by the tool (an output field is carried iff
perturbing it changes the frames; an input field iff can_tcu_port_input writes it) and must
agree with the classification below, which every field of the contract must be in: a new
field fails test_every_contract_field_is_classified until someone says whether, and on which
signals, it travels."""
import json
import subprocess
from pathlib import Path

import cantools
import pytest
from conftest import BUILD, ROOT

from adcs_harness.run import adcs_io
from hil.tcu_protocol import Protocol, e2e_crc

TOOL = BUILD / "host" / "tools" / "adcs_io_can"
DBC = ROOT / "firmware" / "proto" / "tcu.dbc"
IO = adcs_io.load(BUILD)
AXES = "XYZ"

# ---- the classification -------------------------------------------------------------------
# AdcsCycleOutput fields on CAN: field -> (tcu.dbc message, signal or signal stem + X/Y/Z,
# gate).  Gate (firmware/app/adcs_tcu.h): "live" = valid != 0 and mode != SAFE, else the all-off
# command; "coil" = live and coil_enable (the link zeroes a disabled coil's duty, the port
# its on-time); None = always sent.  A one-element field over three signals sets all three.
CAN_OUT = {
    "pwm_duty":       ("TCU_CoilCmd", "Coil_Duty", "coil"),
    "coil_enable":    ("TCU_CoilCmd", "Coil_Enable", "live"),
    "coil_on_time_s": ("TCU_CoilCmd", "Coil_OnTime", "coil"),
    "wheel_voltage":  ("WHL_VoltageCmd", "Whl_Volt", "live"),
    "wheel_enable":   ("WHL_VoltageCmd", "Whl_Enable", "live"),
    "mode":           ("ADCS_Heartbeat", "AHb_Mode", None),
    "valid":          (None, None, None),  # no signal of its own: it is the "live" gate
}
NOT_ON_CAN_OUT = {
    "seq": "ADCS_Sync carries the link manager's own sync counter, not the cycle number",
    "cmd_counter": "application counter; every frame has its own E2E counter",
    "dipole_B": "the unit is commanded in PWM duty (pwm_duty), not in dipole",
    "q_BO_est": "estimator state: ground telemetry (LCM, PIL), nothing for the TCU",
    "omega_BO_est": "estimator state: ground telemetry",
    "gyro_bias_est": "estimator state: ground telemetry",
    "faults": "ADCS_FAULT_* go to the ground; AHb_LinkFaults carries the link's TCU_LINK_F_*",
    "att_valid": "estimator state: ground telemetry",
    "coil_seq": "application counter; TCU_CoilCmd has its own E2E counter",
    "wheel_seq": "application counter; WHL_VoltageCmd has its own E2E counter",
    "mode_reason": "mode log: ground telemetry (AHb_Mode carries the mode itself)",
    "mode_events": "mode log: ground telemetry",
}
# AdcsSensorInput fields filled from TCU telemetry: field -> (message, signal stem + X/Y/Z);
# "valid" gets the bits in CAN_IN_BITS from the frames' freshness.
CAN_IN = {
    "coil_current": ("TCU_CoilCurrent", "Cur_"),
    "wheel_speed":  ("WHL_Speed", "Spd_"),  # only while the tachometers are not otherwise valid
    "valid":        (None, None),
}
CAN_IN_BITS = {"TCU": "TCU_CoilCurrent fresh", "WHEELS": "WHL_Speed fresh (if not already set)"}
NOT_ON_CAN_IN = {
    "seq": "the time authority's cycle number",
    "t_us": "the time authority's clock (the port stamps received frames with it)",
    "mag_B": "magnetometer driver",
    "gyro_B": "gyro driver",
    "sun_B": "sun sensor driver",
    "att_q_BO": "external attitude source (star tracker, or the SIL's truth)",
}
TABLES = {"cycle_output": (CAN_OUT, NOT_ON_CAN_OUT, "CAN_OUT", "NOT_ON_CAN_OUT"),
          "sensor_input": (CAN_IN, NOT_ON_CAN_IN, "CAN_IN", "NOT_ON_CAN_IN")}


def unclassified(which, names):
    """Messages for the fields of a record that are in neither table (or in both, or are in
    a table but not in the record)."""
    on, off, on_name, off_name = TABLES[which]
    msgs = [f"{which}.{n} is not classified: add it to {on_name} in tests/py/{Path(__file__).name} with its "
            f"tcu.dbc signals, or to {off_name} with the reason it does not travel on CAN"
            for n in names if n not in on and n not in off]
    msgs += [f"{which}.{n} is in both {on_name} and {off_name}" for n in names if n in on and n in off]
    msgs += [f"{on_name if n in on else off_name} names {which}.{n}, which the contract does not have"
             for n in sorted(set(on) | set(off)) if n not in names]
    return msgs


def field_names(which):
    return [f["name"] for f in getattr(IO, which).fields]


def signals(db, message, stem, n):
    """The DBC signals of one field: the stem itself, or stem + X/Y/Z."""
    msg = db.get_message_by_name(message)
    names = {s.name for s in msg.signals}
    if stem in names:
        assert n == 1, (message, stem)
        return [msg.get_signal_by_name(stem)]
    return [msg.get_signal_by_name(stem + a) for a in AXES]


def run(*args, stdin=None):
    r = subprocess.run([str(TOOL), *args], input=stdin, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC))


@pytest.fixture(scope="module")
def out_run():
    return run("--output")


def decode(db, frames):
    """Frames -> {message: signals}; each frame must be a known 8-byte frame with a good CRC,
    and each message's counter 0 (the first frame of a fresh link)."""
    p = Protocol(db)
    got = {}
    for f in frames:
        data = bytes.fromhex(f["data"])
        msg = db.get_message_by_frame_id(f["id"])
        assert f["dlc"] == msg.length == len(data) and f["flags"] == 0, f
        assert data[0] == e2e_crc(p.data_id[msg.name], data), f"{msg.name}: bad E2E CRC"
        assert data[1] & 0xF == 0, f"{msg.name}: counter {data[1] & 0xF}, 0 expected"
        assert msg.name not in got, f"{msg.name} twice"
        got[msg.name] = msg.decode(data, decode_choices=True, scaling=True)
    return got


def on_wire(db, out):
    """{(message, signal): expected physical value} of the CAN-carried output fields."""
    live = out["valid"] != 0 and out["mode"] != 0  # mode 0 = SAFE (checked below)
    gate = {None: True, "live": live, "coil": live and out["coil_enable"] != 0}
    want = {}
    for name, (message, stem, g) in CAN_OUT.items():
        if message is None:
            continue
        v = out[name] if isinstance(out[name], list) else [out[name]]
        sigs = signals(db, message, stem, len(v))
        for k, s in enumerate(sigs):
            x = v[k] if len(v) == len(sigs) else v[0]
            if s.length == 1:
                x = int(x != 0)
            want[(message, s.name)] = x if gate[g] else 0
    return want


def close(s, got, want):
    """Within the signal's quantization: C rounds to nearest, so half an LSB (plus float)."""
    return abs(got - want) <= s.scale / 2 * (1 + 1e-6) + 1e-7 * abs(want)


# ---- classification ----------------------------------------------------------------------

@pytest.mark.parametrize("which", ["sensor_input", "cycle_output"])
def test_every_contract_field_is_classified(which):
    msgs = unclassified(which, field_names(which))
    assert not msgs, "\n".join(msgs)


def test_an_unclassified_field_fails_with_a_clear_message():
    # negative control: a field the contract might grow tomorrow
    msgs = unclassified("cycle_output", field_names("cycle_output") + ["wheel_torque_cmd"])
    assert len(msgs) == 1 and "cycle_output.wheel_torque_cmd is not classified" in msgs[0]
    assert "CAN_OUT" in msgs[0] and "NOT_ON_CAN_OUT" in msgs[0]


def test_classified_signals_exist_in_the_dbc(db):
    n = {f["name"]: f["n"] for f in IO.cycle_output.fields}
    for name, (message, stem, _) in CAN_OUT.items():
        if message is not None:
            assert all(s is not None for s in signals(db, message, stem, n[name]))
    for name, (message, stem) in CAN_IN.items():
        if message is not None:
            assert len(signals(db, message, stem, 3)) == 3
    assert set(CAN_IN_BITS) <= set(IO.in_bits)


def test_the_output_fields_on_can_are_those_that_change_the_frames(out_run):
    carried = {p["field"] for p in out_run["perturbed"] if p["changed"]}
    assert [p["field"] for p in out_run["perturbed"]] == field_names("cycle_output")
    assert carried == set(CAN_OUT), (
        f"perturbing changes the frames for {sorted(carried)}, CAN_OUT lists {sorted(CAN_OUT)}")


# ---- (a) output: C encodes, cantools decodes ------------------------------------------------

def test_link_was_healthy_so_the_command_passed(out_run):
    link = out_run["link"]
    assert link["healthy"] and link["link_faults"] == 0 and link["bad_cmd"] == 0, link
    assert link["safe_cycles"] == 0 and link["send_errors"] == 0, link


def test_output_frames_decode_to_what_c_put_in(db, out_run, capsys):
    assert IO.modes[0] == "SAFE"
    cases = [("pattern", out_run["output"], out_run["frames"])]
    for p in out_run["perturbed"]:
        o = dict(out_run["output"])
        o[p["field"]] = p["value"]
        cases.append((f"{p['field']} perturbed", o, p["frames"]))
    worst = {}
    for label, out, frames in cases:
        got = decode(db, frames)
        assert set(got) == {"ADCS_Sync", "TCU_CoilCmd", "WHL_VoltageCmd", "ADCS_Heartbeat"}, label
        for (message, sig), want in on_wire(db, out).items():
            s = db.get_message_by_name(message).get_signal_by_name(sig)
            v = got[message][sig]
            if s.choices:  # the mode: the DBC's choice of the contract's mode name
                assert str(v) == IO.modes[want], (label, sig, str(v), IO.modes[want])
                continue
            assert s.minimum <= want <= s.maximum, (label, sig, want)  # in range: no saturation
            assert close(s, v, want), (label, sig, v, want, s.scale)
            if s.scale != 1:
                worst[sig] = max(worst.get(sig, 0.0), abs(v - want) / s.scale)
    # the gates themselves: valid 0 sends the all-off command
    off = decode(db, next(p for p in out_run["perturbed"] if p["field"] == "valid")["frames"])
    assert all(off["TCU_CoilCmd"][f"Coil_{w}{a}"] == 0 for w in ("Duty", "Enable") for a in AXES)
    assert off["TCU_CoilCmd"]["Coil_OnTime"] == 0
    assert all(off["WHL_VoltageCmd"][f"Whl_{w}{a}"] == 0 for w in ("Volt", "Enable") for a in AXES)
    with capsys.disabled():
        print(f"\n  {len(cases)} output records through CAN; worst error / LSB: "
              + ", ".join(f"{k} {v:.3f}" for k, v in sorted(worst.items())))


# ---- (b) input: cantools encodes, C decodes ------------------------------------------------

CURRENT = [-3.2768, 0.12345, 3.2767]   # A: both ends of the signed range and an off-grid value
SPEED = [-1638.4, 123.456, 1638.35]    # rad/s
T0 = 1_000_000


def telemetry(p, current=CURRENT, speed=SPEED, status=True):
    frames = []
    if status:
        frames.append(p.encode("TCU_Status", {"Sts_State": 0, "Sts_Faults": 0, "Sts_SelfTestPass": 1}))
        frames.append(p.encode("TCU_Heartbeat", {"THb_State": 0, "THb_BootCount": 1, "THb_FwVersion": 1}))
    if current is not None:
        frames.append(p.encode("TCU_CoilCurrent", dict(zip(("Cur_X", "Cur_Y", "Cur_Z"), current))))
    if speed is not None:
        frames.append(p.encode("WHL_Speed", dict(zip(("Spd_X", "Spd_Y", "Spd_Z"), speed))))
    return [{"id": i, "data": d.hex()} for i, d in frames]


def feed(cycles, valid_before):
    return run("--input", "-", stdin=json.dumps({"valid_before": valid_before, "cycles": cycles}))


def bits(*names):
    return sum(IO.in_bits[n] for n in names)


def decoded(db, frames, message, stem):
    f = next(f for f in frames if f["id"] == db.get_message_by_name(message).frame_id)
    sig = db.get_message_by_name(message).decode(bytes.fromhex(f["data"]), scaling=True)
    return [sig[stem + a] for a in AXES]


def test_telemetry_encoded_by_cantools_fills_the_input(db):
    p = Protocol(db)
    frames = telemetry(p)
    others = sum(IO.in_bits.values()) & ~bits(*CAN_IN_BITS)
    r = feed([{"t_us": T0, "frames": frames}], others)
    c = r["cycles"][0]
    before, after, link = c["before"], c["input"], c["link"]
    assert link["rx_ok"] == len(frames) and link["healthy"], link
    assert link["current_fresh"] and link["speed_fresh"], link
    # which fields the port wrote: exactly the ones classified as carried
    written = {k for k in before if after[k] != before[k]}
    assert written == set(CAN_IN), f"can_tcu_port_input wrote {sorted(written)}, CAN_IN lists {sorted(CAN_IN)}"
    assert after["valid"] == others | bits("TCU", "WHEELS")
    for field, (message, stem) in CAN_IN.items():
        if message is None:
            continue
        want = decoded(db, frames, message, stem)  # cantools' physical value of the raw
        asked = dict(coil_current=CURRENT, wheel_speed=SPEED)[field]
        for k, s in enumerate(signals(db, message, stem, 3)):
            assert after[field][k] == pytest.approx(want[k], rel=1e-6, abs=1e-9), (field, k)
            assert close(s, after[field][k], asked[k]), (field, k, after[field][k], asked[k])


def test_wheel_speed_from_can_only_when_the_tachometers_are_not_valid(db):
    r = feed([{"t_us": T0, "frames": telemetry(Protocol(db))}], bits("WHEELS"))
    before, after = r["cycles"][0]["before"], r["cycles"][0]["input"]
    assert after["wheel_speed"] == before["wheel_speed"]
    assert after["valid"] == bits("WHEELS", "TCU")


def test_no_telemetry_clears_the_tcu_bit_and_zeroes_the_current(db):
    r = feed([{"t_us": T0, "frames": telemetry(Protocol(db), current=None, speed=None)}],
             bits("TCU"))
    after = r["cycles"][0]["input"]
    assert after["valid"] == 0 and after["coil_current"] == [0, 0, 0]


def test_a_garbled_frame_is_rejected_not_used(db, capsys):
    p = Protocol(db)
    first = telemetry(p)
    new = [1.5, -1.5, 0.5]
    i, bad = p.encode("TCU_CoilCurrent", dict(zip(("Cur_X", "Cur_Y", "Cur_Z"), new)))  # counter 1
    garbled = bytes([bad[0] ^ 0x5A]) + bad[1:]  # CRC byte corrupted
    j, good = p.encode("TCU_CoilCurrent", dict(zip(("Cur_X", "Cur_Y", "Cur_Z"), new)))  # counter 2
    r = feed([{"t_us": T0, "frames": first},
              {"t_us": T0 + 100_000, "frames": [{"id": i, "data": garbled.hex()}]},
              {"t_us": T0 + 200_000, "frames": [{"id": j, "data": good.hex()}]}], 0)
    c1, c2, c3 = r["cycles"]
    assert c1["link"]["rx_bad_crc"] == 0
    assert c2["link"]["rx_bad_crc"] == 1 and c2["link"]["rx_ok"] == c1["link"]["rx_ok"]
    # not used: the current is still the last good frame's, fresh (100 ms old)
    assert c2["input"]["coil_current"] == c1["input"]["coil_current"]
    assert c2["input"]["valid"] & bits("TCU")
    # and the same values with a good CRC are taken (the rejection was the CRC's doing)
    assert c3["link"]["rx_bad_crc"] == 1 and c3["link"]["rx_ok"] == c1["link"]["rx_ok"] + 1
    assert c3["input"]["coil_current"] == pytest.approx(new, rel=1e-6)
    with capsys.disabled():
        print(f"\n  garbled TCU_CoilCurrent: rx_bad_crc {c1['link']['rx_bad_crc']} -> "
              f"{c2['link']['rx_bad_crc']}, coil_current kept {c2['input']['coil_current']}; "
              f"good copy -> {c3['input']['coil_current']}")
