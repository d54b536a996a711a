"""The PIL comparison must catch what it claims to: a different mode decision, a command
outside the tolerance, a missing record; and the record layout must match the C side."""
from pathlib import Path

import pytest
from conftest import BUILD

from adcs_harness.run import adcs_io
from adcs_harness.pil import pil
from adcs_harness.dev import stack_usage

ROOT = Path(__file__).resolve().parents[2]
IO = adcs_io.load(BUILD)


def rec(**kw):
    r = {k: 0 for k in IO.cycle_output.names}
    r.update(kw)
    return r


def compare(a, b, tol):
    return pil.compare(a, b, tol, pil.exact_fields(IO), pil.command_fields(IO))


def test_identical_sequences_pass():
    a = [rec(seq=i, mode=1, **{"pwm_duty[0]": 0.25}) for i in range(5)]
    assert compare(a, [dict(x) for x in a], 1e-3)["ok"]


def test_mode_difference_fails():
    a = [rec(seq=i, mode=1) for i in range(5)]
    b = [dict(x) for x in a]
    b[3]["mode"] = 2
    res = compare(a, b, 1e-3)
    assert not res["ok"] and res["exact_mismatches"] == 1
    assert res["first_exact_mismatch"]["seq"] == 3


def test_every_integer_output_field_is_compared_exactly():
    for name in pil.exact_fields(IO):
        a, b = [rec(seq=1)], [rec(seq=1)]
        b[0][name] = 1 if name != "seq" else 2
        assert not compare(a, b, 1e-3)["ok"], name


def test_command_outside_tolerance_fails_inside_passes():
    a = [rec(seq=0, **{"wheel_voltage[1]": 10.0})]
    assert compare(a, [rec(seq=0, **{"wheel_voltage[1]": 10.0 + 5e-4})], 1e-3)["ok"]
    assert not compare(a, [rec(seq=0, **{"wheel_voltage[1]": 10.0 + 2e-3})], 1e-3)["ok"]


def test_length_mismatch_fails():
    assert not compare([rec()], [rec(), rec()], 1e-3)["ok"]


def test_stack_tool_finds_recursion_and_deepest_path(tmp_path):
    (tmp_path / "a.ci").write_text(
        'graph: { title: "a.c"\n'
        'node: { title: "main" label: "main\\na.c:1:5\\n16 bytes (static)" }\n'
        'node: { title: "f" label: "f\\na.c:2:5\\n100 bytes (static)" }\n'
        'node: { title: "g" label: "g\\na.c:3:5\\n8 bytes (static)" }\n'
        'edge: { sourcename: "main" targetname: "f" label: "a.c:1:9" }\n'
        'edge: { sourcename: "main" targetname: "g" label: "a.c:1:9" }\n}\n')
    frames, calls = stack_usage.load(tmp_path)
    depth, path = stack_usage.worst("main", frames, calls, [], {}, [])
    assert depth == 116 and path == ["main", "f"]
    calls["f"] = {"main"}
    problems = []
    stack_usage.worst("main", frames, calls, [], {}, problems)
    assert any(p.startswith("recursion") for p in problems)
