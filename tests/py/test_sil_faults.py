"""The SIL runner under faults (issue 15): nothing lost, nothing forged, no traceback.

Each case is provoked and checked for its exit status, the one line the runner prints, the
status/error of its summary and the absence of a traceback.  Every wait is bounded; nothing
here asserts on timing.  Two-process runs stay in sil_run.py's private network namespace."""
import json
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "e2e"))
import silutil as su  # noqa: E402
from adcs_harness.run import sil_run  # noqa: E402  (tools/, on the path from conftest)

REAL = su.real_bin("adcs_sil1").exists() and su.real_bin("adcs_plant").exists()
needs_real = pytest.mark.skipif(not REAL, reason="SIL binaries not built (make _sil-bins)")
LONG = "1000000"  # simulated seconds: far more than any test waits for


def popen_run(*args, group=False):
    cmd = [su.PY, str(su.RUNNER), "--build", str(su.BUILD), "--no-plots", *map(str, args)]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=group)


def runner_lines(stderr):
    return [ln for ln in stderr.splitlines() if ln.startswith("[sil_run]")]


def assert_clean(stderr):
    assert "Traceback" not in stderr, stderr


def wait_for(cond, limit_s=120.0, what="condition"):
    t_end = time.monotonic() + limit_s
    while time.monotonic() < t_end:
        v = cond()
        if v:
            return v
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def partial_dir(out):
    return next(iter(out.parent.glob(out.name + ".partial-*")), None)


def csv_growing(out):
    d = partial_dir(out)
    f = d / "sil.csv" if d else None
    return f is not None and f.exists() and f.stat().st_size > 20000


def descendants(pid):
    """pids of every process below pid (from /proc/<pid>/task/*/children)."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        for t in Path(f"/proc/{p}/task").glob("*"):
            try:
                kids = [int(x) for x in (t / "children").read_text().split()]
            except OSError:
                kids = []
            out += kids
            todo += kids
    return out


def child_named(pid, name):
    for c in descendants(pid):
        try:
            if Path(f"/proc/{c}/comm").read_text().strip() == name:
                return c
        except OSError:
            pass
    return None


def check_whole_outputs(out, summary):
    """sil.csv: whole rows only; sil_sim.lcmlog: whole events, none after the time reached."""
    text = (out / "sil.csv").read_text()
    assert text.endswith("\n")
    rows = text.splitlines()
    n = len(rows[0].split(","))
    assert len(rows) > 2 and all(len(r.split(",")) == n for r in rows)
    t_end = summary["sim_time_s"]
    assert t_end and float(rows[-1].split(",")[0]) <= t_end
    raw = (out / "sil_sim.lcmlog").read_bytes()
    pos, last_t = 0, -1
    while pos < len(raw):
        magic, _num, t_us, clen, dlen = struct.unpack_from(">IqqII", raw, pos)
        assert magic == 0xEDA1DA01
        pos += 28 + clen + dlen
        last_t = t_us
    assert pos == len(raw), "the sim log ends inside an event"
    assert 0 <= last_t <= t_end * 1e6
    json.loads((out / "run_stats.json").read_text())


def interrupt(tmp_path, sig, *args, group=False):
    out = tmp_path / "o"
    p = popen_run("--duration-s", LONG, "--out", out, *args, "default", group=group)
    try:
        wait_for(lambda: csv_growing(out) or p.poll() is not None, what="the run's CSV")
        assert p.poll() is None
        if group:
            os.killpg(p.pid, sig)  # as Ctrl-C does: the whole process group
        else:
            p.send_signal(sig)
        _, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    assert_clean(err)
    assert p.returncode == 128 + sig, err
    lines = runner_lines(err)
    assert lines and f"interrupted by {signal.Signals(sig).name}" in lines[-1], err
    s = su.summary(out)
    assert s["status"] == "interrupted" and s["error"], s
    check_whole_outputs(out, s)
    assert partial_dir(out) is None and not (tmp_path / "o.lock").exists()
    return out, s


@needs_real
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupt_single_process(tmp_path, sig):
    interrupt(tmp_path, sig, "--single-process")


@needs_real
def test_interrupt_two_process_ctrl_c_to_the_group(tmp_path):
    _, s = interrupt(tmp_path, signal.SIGINT, "--can", group=True)
    assert "SIGINT" in s["error"]


@needs_real
def test_interrupt_two_process_sigterm(tmp_path):
    interrupt(tmp_path, signal.SIGTERM)


def test_ctrl_c_while_the_firmware_hangs_ends_the_run_now(tmp_path):
    """The plant blocks SIGINT while its cycles run; waiting on a hung firmware it still asks
    for the signal, so Ctrl-C ends the run at once (exit 130, the wait named), not after the
    lockstep's timeout (600 s here: the test's own bound is 120 s)."""
    import threading
    out = tmp_path / "o"
    env = dict(os.environ, ADCS_STANDIN_FW_HANG_AT="57")
    cmd = [su.PY, str(su.RUNNER), "--build", str(su.BUILD), "--no-plots", "--standin",
           "--out", str(out), "--duration-s", "60", "--timeout-s", "600", str(su.STANDIN_SCN)]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=env, start_new_session=True)
    lines, hung = [], threading.Event()

    def read():
        for ln in p.stderr:
            lines.append(ln)
            if "standin_fw: hung at seq 57" in ln:
                hung.set()
    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        assert hung.wait(120), "".join(lines)
        os.killpg(p.pid, signal.SIGINT)
        p.wait(timeout=120)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    reader.join(10)
    err = "".join(lines)
    assert_clean(err)
    assert p.returncode == 130, err
    s = su.summary(out)
    assert s["status"] == "interrupted", s
    assert "waiting for the firmware's answer to seq 57" in s["error"], s
    assert "after 57 whole cycles" in s["error"], s
    check_whole_outputs(out, s)


@needs_real
def test_second_run_into_the_same_out_is_refused(tmp_path):
    out = tmp_path / "o"
    first = popen_run("--single-process", "--duration-s", LONG, "--out", out, "default")
    try:
        wait_for(lambda: (tmp_path / "o.lock").exists() or first.poll() is not None,
                 what="the first run's lock")
        r = su.sil_run("--single-process", "--duration-s", 10, "--out", out, "default")
        assert_clean(r.stderr)
        assert r.returncode == sil_run.EXIT_BUSY, r.stderr
        line = runner_lines(r.stderr)[-1]
        assert f"in use by run pid {first.pid}" in line and "o.lock" in line
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=120)
    assert first.returncode == 130


@needs_real
def test_stale_lock_is_taken_over(tmp_path):
    dead = subprocess.Popen(["true"])
    dead.wait()
    (tmp_path / "o.lock").write_text(f"{dead.pid}\n")
    r = su.sil_run("--single-process", "--duration-s", 20, "--no-plots", "--out",
                   tmp_path / "o", "default")
    assert r.returncode == 0, r.stderr
    assert "stale lock" in r.stderr and not (tmp_path / "o.lock").exists()


@needs_real
def test_validation_failure_leaves_the_previous_outputs(tmp_path):
    out = tmp_path / "o"
    r = su.sil_run("--single-process", "--duration-s", 20, "--no-plots", "--out", out, "default")
    assert r.returncode == 0, r.stderr
    before = {f.name: f.read_bytes() for f in out.iterdir()}
    bad = tmp_path / "bad.scn"
    bad.write_text("run.duration_s = 20 s\nno.such_key = 1\n")
    r = su.sil_run("--single-process", "--out", out, bad)
    assert_clean(r.stderr)
    assert r.returncode == 2, r.stderr
    assert "scenario" in runner_lines(r.stderr)[-1]
    assert {f.name: f.read_bytes() for f in out.iterdir()} == before
    rej = json.loads((tmp_path / "o.rejected.json").read_text())
    assert rej["status"] == "rejected" and rej["error"]


def rejected_case(tmp_path, scenario, words):
    out = tmp_path / "o"
    r = su.sil_run("--single-process", "--out", out, scenario)
    assert_clean(r.stderr)
    assert r.returncode == 2, r.stderr
    lines = runner_lines(r.stderr)
    assert len(lines) == 1 and all(w in lines[0] for w in words), r.stderr
    assert not out.exists()
    return lines[0]


def test_non_utf8_scenario(tmp_path):
    bad = tmp_path / "latin1.scn"
    bad.write_bytes(b"run.duration_s = 20 s\n# caf\xe9\n")
    rejected_case(tmp_path, bad, ["not UTF-8", "line 2"])
    rej = json.loads((tmp_path / "o.rejected.json").read_text())
    assert rej["status"] == "rejected" and "not UTF-8" in rej["error"]


def test_directory_as_scenario(tmp_path):
    d = tmp_path / "dir.scn"
    d.mkdir()
    rejected_case(tmp_path, d, ["is a directory"])


def test_device_as_scenario(tmp_path):
    rejected_case(tmp_path, "/dev/zero", ["not a regular file"])


@needs_real
def test_output_path_that_cannot_be_created(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = su.sil_run("--single-process", "--duration-s", 10, "--out", blocker / "o", "default")
    assert_clean(r.stderr)
    assert r.returncode == sil_run.EXIT_IO, r.stderr
    line = runner_lines(r.stderr)[-1]
    assert "cannot create the output directory" in line and str(blocker) in line


@needs_real
def test_full_disk(tmp_path):
    small = tmp_path / "small"
    small.mkdir()
    script = (f"mount -t tmpfs -o size=2m tmpfs {small} && exec {su.PY} {su.RUNNER} "
              f"--build {su.BUILD} --quiet --no-plots --single-process --duration-s 5000 "
              f"--out {small}/o default")
    r = subprocess.run(["unshare", "-m", "bash", "-c", script], capture_output=True, text=True,
                       timeout=300)
    if "mount" in r.stderr and r.returncode == 32:
        pytest.skip("cannot mount a tmpfs here")
    if "cannot change root filesystem propagation" in r.stderr:
        # a chroot whose root is not a mount point (the fresh-root check): no private mount
        # namespace can be made without the tmpfs leaking into the host's mount table
        pytest.skip("no private mount namespace here (root is not a mount point)")
    assert_clean(r.stderr)
    assert r.returncode == sil_run.EXIT_IO, r.stderr
    line = runner_lines(r.stderr)[-1]
    assert "disk full" in line or "No space left" in line, r.stderr


@needs_real
@pytest.mark.parametrize("who", ["adcs_sil1", "adcs_plant", "adcs_fw"])
def test_killed_process(tmp_path, who):
    out = tmp_path / "o"
    args = ["--single-process"] if who == "adcs_sil1" else ["--timeout-s", "1"]
    p = popen_run(*args, "--duration-s", LONG, "--out", out, "default")
    try:
        wait_for(lambda: csv_growing(out) or p.poll() is not None, what="the run's CSV")
        pid = wait_for(lambda: child_named(p.pid, who), what=who)
        os.kill(pid, signal.SIGKILL)
        _, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    assert_clean(err)
    line = runner_lines(err)[-1]
    assert "killed by signal 9 (SIGKILL)" in line, err
    assert p.returncode == sil_run.EXIT_KILLED, err
    s = su.summary(out)
    assert s["status"] == "failed" and "SIGKILL" in s["error"]
    if who == "adcs_sil1" and "csv_note" in s:  # the writer may or may not have been mid-row
        assert "truncated" in s["csv_note"]


@needs_real
@pytest.mark.parametrize("who", ["adcs_sil1", "adcs_fw"])
def test_stopped_process(tmp_path, who):
    out = tmp_path / "o"
    args = ["--single-process"] if who == "adcs_sil1" else []
    p = popen_run(*args, "--timeout-s", "1", "--duration-s", LONG, "--out", out, "default")
    try:
        wait_for(lambda: csv_growing(out) or p.poll() is not None, what="the run's CSV")
        pid = wait_for(lambda: child_named(p.pid, who), what=who)
        os.kill(pid, signal.SIGSTOP)
        _, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    assert_clean(err)
    assert p.returncode == 3, err
    line = runner_lines(err)[-1]
    assert "stopped" in line, err
    s = su.summary(out)
    assert s["status"] == "failed" and "stopped" in s["error"]


def test_non_finite_numbers_become_null(tmp_path):
    f = tmp_path / "run_stats.json"
    f.write_text('{"status": 0, "max_abs_pwm": nan, "real_time_factor": -inf, "error": ""}\n')
    stats, fixed = sil_run.read_json_lenient(f)
    assert fixed and stats["max_abs_pwm"] is None and stats["real_time_factor"] is None
    s = sil_run.write_json(tmp_path / "summary.json",
                           {"status": "ok", "final_rate_deg_s": float("nan"),
                            "x": [1.0, float("inf")]})
    text = (tmp_path / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    back = json.loads(text)
    assert back["final_rate_deg_s"] is None and back["x"] == [1.0, None]
    assert back["non_finite"] == ["final_rate_deg_s", "x[1]"] == s["non_finite"]


def test_truncated_csv_is_named(tmp_path):
    f = tmp_path / "sil.csv"
    f.write_text("t_s,a,b\n0,1,2\n1,3,4\n2,5")
    cols, note = sil_run.load_csv_whole(f)
    assert list(sil_run.load_csv(f)) == ["t_s", "a", "b"]
    assert list(cols["t_s"]) == [0.0, 1.0]
    assert "truncated" in note and "2 of 3 fields" in note and "2 whole rows" in note
