"""Monte Carlo campaigns (tools/adcs_harness/campaign/mc.py, issue 17): the campaign format's errors, the
Clopper-Pearson bound, runs independent of the cluster, resume, a killed worker."""
import json
import math
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import BUILD, ROOT

PY = str(ROOT / ".venv" / "bin" / "python") if (ROOT / ".venv" / "bin" / "python").exists() \
    else sys.executable
MC = [PY, str(ROOT / "tools" / "adcs_harness" / "campaign" / "mc.py"), "--build", str(BUILD)]
CAMPAIGN = ROOT / "tests" / "mc" / "short20.mc"
SIL1 = BUILD / "host" / "sil" / "adcs_sil1"
needs_sil = pytest.mark.skipif(not SIL1.exists(), reason=f"{SIL1} not built")
HEAD = f"campaign.scenario = {ROOT}/sim/scenarios/default.scn\ncampaign.runs = 20 -\n" \
       "campaign.seed = 1 -\n"


def mc(*args, **kw):
    return subprocess.run([*MC, *map(str, args)], capture_output=True, text=True, **kw)


def table(out):
    return pd.read_parquet(Path(out) / "runs.parquet").sort_values("index") \
        .reset_index(drop=True)


def wait_for(pred, what, limit_s=300):
    """Poll for a state (a safety limit only: no timing is asserted)."""
    t0 = time.monotonic()
    while not pred():
        if time.monotonic() - t0 > limit_s:
            pytest.fail(f"{what}: not within {limit_s} s")
        time.sleep(0.05)


# ---------------------------------------------------------------------------------------
# Statistics and draws against hand values
def test_clopper_pearson_lower_bound_hand_cases():
    from scipy.stats import binom
    from adcs_harness.campaign import mc_report
    # n/n passes: the bound solves p^n = 0.05
    assert mc_report.lower_bound(20, 20) == pytest.approx(0.05 ** (1 / 20), rel=1e-12)
    assert mc_report.lower_bound(1000, 1000) == pytest.approx(0.05 ** (1 / 1000), rel=1e-12)
    assert mc_report.lower_bound(0, 20) == 0.0
    # k of n: by definition P(X >= k | p_L) = 0.05 for X ~ Binomial(n, p_L)
    for k, n in ((19, 20), (10, 20), (97, 100)):
        lb = mc_report.lower_bound(k, n)
        assert binom.sf(k - 1, n, lb) == pytest.approx(0.05, abs=1e-9)


def test_requirement_expressions_evaluate_like_hand_arithmetic(tmp_path):
    from adcs_harness.campaign import mc_campaign
    names = {"detumble_time_s", "final_rate_deg_s", "final_attitude_error_deg",
             "orbit_period_s"}
    s = {"detumble_time_s": 8000.0, "orbit_period_s": 5700.0, "final_rate_deg_s": 0.01,
         "final_attitude_error_deg": 4.0}
    cases = [("detumble_time_s < 1.5 orbit", 8000 < 1.5 * 5700),
             ("detumble_time_s < 1.4 orbit", 8000 < 1.4 * 5700),
             ("detumble_time_s <= 2.3 h", 8000 <= 2.3 * 3600),
             ("final_rate_deg_s < 0.001 rad/s", 0.01 < math.degrees(0.001)),
             ("abs(final_attitude_error_deg - 5 deg) < 2 deg and not final_rate_deg_s > 1 deg/s",
              True),
             ("final_attitude_error_deg > 5 deg or -final_rate_deg_s * 2 > -0.03 deg/s", True)]
    for text, want in cases:
        assert mc_campaign.Expr(text, names).evaluate(s) is want, text
    # a figure the run did not produce (null: no detumble) is a miss, not an error
    assert mc_campaign.Expr("detumble_time_s < 2 orbit", names).evaluate(
        {"detumble_time_s": None, "orbit_period_s": 5700.0}) is False


def test_draws_follow_their_distributions(tmp_path):
    from adcs_harness.campaign import mc_campaign
    f = tmp_path / "d.mc"
    f.write_text(HEAD + "body.inertia = normal(20 20 20, 1, 19, 21.5) kg*m^2\n"
                 "init.q_BO = attitude() -\ninit.omega_BN = direction(uniform(1, 3)) deg/s\n"
                 "mag.noise = choice(30, 50) nT\ncoil.max_dipole = uniform(6 6 6, 8, common) A*m^2\n"
                 "fault.gyro.0.probability = 0.25 -\nfault.gyro.0.kind = stuck\n"
                 "fault.gyro.0.start = 10 s\n")
    c = mc_campaign.parse(f, runs=4000, summary_names=set())
    rows = [c.draw(i)[1] for i in range(4000)]
    J = np.array([[r[f"body.inertia[{k}]"] for k in range(3)] for r in rows])
    assert J.min() >= 19 and J.max() <= 21.5 and J.min() < 19.05 and J.max() > 21.4
    q = np.array([[r[f"init.q_BO[{k}]"] for k in range(4)] for r in rows])
    assert np.allclose(np.linalg.norm(q, axis=1), 1, atol=1e-12)
    # uniform on SO(3): each of x, y, z of a unit quaternion has mean 0 and E[x^2] = 1/4
    assert np.all(np.abs(q[:, 1:].mean(axis=0)) < 0.03)
    assert np.allclose((q[:, 1:] ** 2).mean(axis=0), 0.25, atol=0.02)
    w = np.array([[r[f"init.omega_BN[{k}]"] for k in range(3)] for r in rows])
    m = np.linalg.norm(w, axis=1)
    assert m.min() >= 1 and m.max() <= 3
    assert np.all(np.abs((w / m[:, None]).mean(axis=0)) < 0.04)
    assert {r["mag.noise"] for r in rows} == {30.0, 50.0}
    d = np.array([[r[f"coil.max_dipole[{k}]"] for k in range(3)] for r in rows])
    assert np.all(d[:, 0] == d[:, 1]) and np.all(d[:, 1] == d[:, 2])  # one variate: common
    active = np.mean([r["fault.gyro.0.active"] for r in rows])
    assert 0.22 < active < 0.28
    # run i depends on (master seed, i) only: not on the run count
    c2 = mc_campaign.parse(f, runs=7, summary_names=set())
    assert c2.draw(5) == c.draw(5)


# ---------------------------------------------------------------------------------------
# Malformed campaigns: one line naming file, line and key; exit 2; no traceback
@needs_sil
@pytest.mark.parametrize("line,msg", [
    ("body.inertia = gauss(20, 2) kg*m^2", "body.inertia: unknown distribution 'gauss'"),
    ("body.inertia = normal(20 20 20, -2) kg*m^2", "body.inertia: normal(): sigma must be > 0"),
    ("body.inertia = normal(20 20 20, 2 kg*m^2", "body.inertia:"),
    ("body.inertiax = normal(20 20 20, 2) kg*m^2", "body.inertiax: unknown key"),
    ("body.inertia = normal(20 20 20, 2) kg", "body.inertia: unit 'kg' not allowed"),
    ("fw.no_such.param = uniform(0, 1) -", "fw.no_such.param: no such firmware parameter"),
    ("mag.noise = uniform(30, 70)", "mag.noise: a dispersion needs its unit"),
    ("require.x = detumble_time_s < 1.5 furlong", "require.x: unknown unit 'furlong'"),
    ("require.x = detumble_time_s < 1.5", "require.x: compares a time with a number"),
    ("require.x = no_such_figure_s < 3 s", "require.x: 'no_such_figure_s' is not a summary"),
    ("require.x = __import__('os').system('true') < 3", "require.x: cannot read"),
    ("require.x = detumble_time_s < 3 s and final_rate_deg_s", "require.x: 'and' needs"),
    ("run.seed = uniform(0, 9) -", "run.seed: the noise seed is derived per run"),
    ("campaign.figures = final_rate_deg_s no_such_figure -",
     "campaign.figures: no summary.json figure 'no_such_figure'"),
    ("campaign.figures = final_rate_deg_s", "campaign.figures: expected summary.json figure"),
])
def test_malformed_campaign_is_one_clear_line(tmp_path, line, msg):
    f = tmp_path / "bad.mc"
    f.write_text(HEAD + line + "\n")
    r = mc(f, "--check")
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"mc: {f}:4: {msg}"), r.stderr


@needs_sil
def test_impossible_requirement_is_refused_with_its_line(tmp_path):
    f = tmp_path / "imp.mc"
    f.write_text(HEAD + "require.d = detumble_time_s < 1.5 orbit\n"
                 "require.d.probability = 0.997 -\n")
    r = mc(f, "--out", tmp_path / "o")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [
        f"mc: {f}:5: require.d.probability: 0.997 cannot be demonstrated with 20 runs (even "
        f"20/20 passes give a 95 % lower bound of {0.05 ** (1 / 20):.4g}); it needs at least "
        f"{math.ceil(math.log(0.05) / math.log(0.997))} runs"]
    assert not (tmp_path / "o").exists()  # nothing run


@needs_sil
def test_shipped_campaigns_are_valid():
    for name in ("default_mc", "paper001_mc"):
        r = mc(name, "--check")
        assert r.returncode == 0, r.stderr
    assert int(re.search(r"campaign.runs\s*=\s*(\d+)",
                         (ROOT / "sim/campaigns/default_mc.mc").read_text()).group(1)) >= 1000


# ---------------------------------------------------------------------------------------
# Campaigns on clusters
@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The 20-run campaign on a local cluster of 2 workers."""
    if not SIL1.exists():
        pytest.skip(f"{SIL1} not built")
    out = tmp_path_factory.mktemp("mc") / "local"
    r = mc(CAMPAIGN, "--workers", 2, "--out", out)
    assert r.returncode == 0, r.stderr
    return out, table(out)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def external_cluster(tmp_path):
    """`dask scheduler` and two `dask worker` (no nanny: a killed worker stays dead) on
    loopback -> (address, worker processes)."""
    dask = str(Path(PY).parent / "dask")
    port = free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=subprocess.DEVNULL,
                              stderr=open(tmp_path / "scheduler.log", "w"))]
    workers = []
    for k in range(2):
        workers.append(subprocess.Popen(
            [dask, "worker", addr, "--nthreads", "1", "--no-nanny", "--no-dashboard",
             "--host", "127.0.0.1"], stdout=subprocess.DEVNULL,
            stderr=open(tmp_path / f"worker{k}.log", "w")))
    procs += workers
    try:
        from distributed import Client
        with Client(addr, timeout=60) as cl:
            cl.wait_for_workers(2, timeout=120)
        yield addr, workers
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()


@needs_sil
def test_local_campaign_records_what_the_plant_flew(reference):
    out, df = reference
    assert list(df["index"]) == list(range(20))
    assert df["exit_code"].eq(0).all()
    # the plant's own initial rate (relative to the orbital frame, which turns at 360/T
    # deg/s) against the drawn inertial rate
    w = np.linalg.norm(df[[f"init.omega_BN[{k}]" for k in range(3)]].to_numpy(), axis=1)
    orbit_rate = 360.0 / df["orbit_period_s"].to_numpy()
    assert np.all(np.abs(df["initial_rate_deg_s"] - w) <= 1.05 * orbit_rate + 1e-3)
    assert 0 < df["fault.gyro.0.active"].sum() < 20
    # requirement_missed exactly where the plant's final rate is not below 1.5 deg/s; the
    # outputs of those runs are kept, those of the passing ones are not
    missed = df["final_rate_deg_s"] >= 1.5
    assert 0 < missed.sum() < 20
    assert list(df["status"]) == ["requirement_missed" if m else "ok" for m in missed]
    assert list(df["req.calm"]) == list(~missed)
    for i, m in zip(df["index"], missed):
        assert (out / "runs" / f"run_{i:06d}" / "sil.csv").exists() == m
        assert not (out / "runs" / f"run_{i:06d}" / "sil_sim.lcmlog").exists()  # --no-sim-log
    assert json.loads((out / "state.json").read_text())["status"] == "complete"
    rep = (out / "report.md").read_text()
    assert "Clopper-Pearson" in rep and "| rate |" in rep
    k = int((~missed).sum())
    from scipy.stats import binom  # the bound by its definition, not by the report's code
    lb = float(re.search(r"\| calm \|[^\n]*\| (0\.\d+) \| met \|", rep).group(1))
    assert binom.sf(k - 1, 20, lb) == pytest.approx(0.05, abs=5e-4)


@needs_sil
def test_printed_command_reruns_a_run_alone_bit_for_bit(reference, tmp_path):
    out, df = reference
    rep = (out / "report.md").read_text()
    m = re.search(r"- run (\d+):.*\n  `([^`]+)`", rep)
    i, cmd = int(m.group(1)), shlex.split(m.group(2))
    cmd[cmd.index("--out") + 1] = str(tmp_path / "again")
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "again" / "summary.json").read_text())
    row = df[df["index"] == i].iloc[0]
    for k in ("final_attitude_error_deg", "final_rate_deg_s", "initial_rate_deg_s",
              "cycles", "max_abs_pwm"):
        assert s[k] == row[k], k


@needs_sil
def test_external_scheduler_gives_identical_runs(reference, external_cluster, tmp_path):
    addr, _ = external_cluster
    r = mc(CAMPAIGN, "--scheduler", addr, "--out", tmp_path / "ext")
    assert r.returncode == 0, r.stderr
    pd.testing.assert_frame_equal(table(tmp_path / "ext"), reference[1])


@needs_sil
def test_killed_worker_loses_no_run(reference, external_cluster, tmp_path):
    addr, workers = external_cluster
    out = tmp_path / "kill"
    p = subprocess.Popen([*MC, str(CAMPAIGN), "--scheduler", addr, "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # kill a worker while it is running a SIL run
    wait_for(lambda: any(Path(out, "runs").glob("run_*/")) or p.poll() is not None,
             "a run started")
    workers[0].kill()
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    pd.testing.assert_frame_equal(table(out), reference[1])


@needs_sil
def test_interrupt_keeps_finished_runs_and_resume_does_only_the_rest(reference, tmp_path):
    out = tmp_path / "int"
    p = subprocess.Popen([*MC, str(CAMPAIGN), "--workers", "2", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for(lambda: any((out / "parts").glob("*.json")) or p.poll() is not None,
             "a first batch")
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    assert "Traceback" not in err
    first = table(out)
    assert 0 < len(first) < 20
    assert json.loads((out / "state.json").read_text())["status"] == "interrupted"
    assert "INTERRUPTED" in (out / "report.md").read_text()
    # the finished rows are whole and the reference's
    ref = reference[1].set_index("index")
    pd.testing.assert_frame_equal(first.set_index("index"), ref.loc[first["index"]],
                                  check_dtype=False)
    r = mc(CAMPAIGN, "--workers", 2, "--out", out)
    assert r.returncode == 0, r.stderr
    assert f"resuming: {len(first)} of 20 runs already done, {20 - len(first)} to run" \
        in r.stderr
    assert json.loads((out / "state.json").read_text())["ran_now"] == 20 - len(first)
    pd.testing.assert_frame_equal(table(out), reference[1])


@needs_sil
def test_other_campaign_in_the_same_out_is_refused(reference, tmp_path):
    out, _ = reference
    f = tmp_path / "other.mc"
    f.write_text(CAMPAIGN.read_text().replace("campaign.seed     = 42 -", "campaign.seed = 43 -")
                 .replace("../../sim", f"{ROOT}/sim"))
    r = mc(f, "--out", out)
    assert r.returncode == 2 and "holds the results of another campaign" in r.stderr


@needs_sil
def test_a_run_past_its_timeout_is_a_result_row(tmp_path):
    # 4 orbits in 0.05 s of wall clock: no machine is that fast
    f = tmp_path / "slow.mc"
    f.write_text(HEAD.replace("campaign.runs = 20 -", "campaign.runs = 2 -") +
                 "campaign.timeout = 0.05 s\nmag.noise = uniform(40, 60) nT\n")
    r = mc(f, "--workers", 1, "--out", tmp_path / "o")
    assert r.returncode == 0, r.stderr
    df = table(tmp_path / "o")
    assert list(df["index"]) == [0, 1] and set(df["status"]) == {"timeout"}
    assert df["error"].str.contains("campaign.timeout").all()
    left = subprocess.run(["pgrep", "-f", str(tmp_path / "o")], capture_output=True, text=True)
    assert left.stdout == ""  # no orphaned SIL


# ---------------------------------------------------------------------------------------
# The worst runs' full outputs; the campaign benchmark
def test_requirement_margin_is_the_distance_to_failing():
    from adcs_harness.campaign import mc_campaign
    names = {"detumble_time_s", "final_rate_deg_s", "orbit_period_s"}
    s = {"detumble_time_s": 8000.0, "orbit_period_s": 5700.0, "final_rate_deg_s": 0.5}
    E = lambda t: mc_campaign.Expr(t, names)  # noqa: E731
    assert E("detumble_time_s < 1.5 orbit").margin(s) == pytest.approx(1.5 * 5700 - 8000)
    assert E("final_rate_deg_s >= 0.2 deg/s").margin(s) == pytest.approx(0.3)
    assert E("detumble_time_s < 1 orbit and final_rate_deg_s < 1 deg/s").margin(s) is None
    assert E("detumble_time_s < 2 orbit").margin({"detumble_time_s": None}) == -math.inf


@needs_sil
def test_worst_runs_are_rerun_with_full_outputs(reference):
    out, df = reference
    # the 3 (default --worst) of smallest margin of the first requirement, rate:
    # final_rate_deg_s < 3 deg/s -> 3 - final_rate_deg_s, ties by index
    want = sorted(zip(3.0 - df["final_rate_deg_s"], df["index"]))[:3]
    dirs = sorted(p.name for p in (out / "worst").iterdir())
    assert dirs == sorted(f"run_{int(i):06d}" for _, i in want)
    for _, i in want:
        d = out / "worst" / f"run_{int(i):06d}"
        assert (d / "sil.csv").exists() and (d / "sil_sim.lcmlog").exists()
        s = json.loads((d / "summary.json").read_text())
        row = df[df["index"] == i].iloc[0]
        for k in ("final_rate_deg_s", "final_attitude_error_deg", "cycles"):
            assert s[k] == row[k], k  # the same run, bit for bit, with every output
    rep = (out / "report.md").read_text()
    assert "re-run with every output" in rep
    assert all(f"`worst/run_{int(i):06d}/`" in rep for _, i in want)


def test_bench_saturation_estimate_is_cores_over_batch_times_run_time():
    from adcs_harness.bench import bench_mc
    lines = bench_mc.saturation_lines(100.0, 2.0, 4.0, cores=3200)
    # 3200 cores / (1 x 2 s) = 1600 tasks/s; batch 20: 80 tasks/s (under 100)
    assert any(re.search(r"\s1\s+1600\s+1600%\s+SATURATED", ln) for ln in lines)
    assert any(re.search(r"\s20\s+80\s+80%$", ln) for ln in lines)
    # the smallest batch that avoids it: 3200 / (100 x 2) = 16 -> 17; at 4 s: 8 -> 9
    assert any("batch >= 17 avoids" in ln for ln in lines)
    assert any("batch >= 9 avoids" in ln for ln in lines)


@needs_sil
def test_bench_prints_its_table_from_one_invocation(tmp_path):
    import shutil
    build = tmp_path / "build"  # the benchmark's outputs under a build of its own
    build.mkdir()
    for p in BUILD.iterdir():
        if p.name != "bench-mc":
            (build / p.name).symlink_to(p)
    r = subprocess.run([PY, str(ROOT / "tools" / "adcs_harness" / "bench" / "bench_mc.py"), "--build", str(build),
                        "--runs", "2", "--duration-s", "60", "--tasks", "20",
                        "--full-run-s", "5"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for row in ("serial loop (subprocess.run)", "mc.py, 1 Dask worker",
                "mc.py, 2 Dask workers", "tasks/s", "avoids saturation"):
        assert row in r.stdout, row
    res = json.loads((build / "bench-mc" / "bench_mc.json").read_text())
    assert res["serial"]["runs"] == res["w1"]["runs"] == res["w2"]["runs"] == 2
    # the serial loop ran the very scenarios of the campaign
    assert sorted(p.name for p in (build / "bench-mc" / "serial_a").iterdir()) == \
        ["run_000000", "run_000001"]
    shutil.rmtree(build / "bench-mc")


def test_campaign_figures_choose_the_reports_figures_and_know_the_stands(tmp_path):
    """campaign.figures picks what the report tabulates; a stand's figures are names too."""
    from adcs_harness.campaign import mc_campaign
    f = tmp_path / "figs.mc"
    f.write_text(HEAD + "campaign.figures = stand_settling_time_s final_rate_deg_s -\n")
    c = mc_campaign.parse(f)
    assert c.figures == ("stand_settling_time_s", "final_rate_deg_s")
    import pandas as pd
    from adcs_harness.campaign import mc_report
    df = pd.DataFrame({"index": [0, 1, 2], "seed": [1, 2, 3], "status": ["ok"] * 3,
                       "error": [None] * 3, "stand_settling_time_s": [300.0, 310.0, 320.0],
                       "final_rate_deg_s": [0.1, 0.2, 0.3], "detumble_time_s": [1.0, 2.0, 3.0]})
    mc_report.write(c, df, None, tmp_path, tmp_path, True, lambda i, s: "cmd")
    rep = (tmp_path / "report.md").read_text()
    assert "| stand_settling_time_s | 3 |" in rep and "| final_rate_deg_s | 3 |" in rep
    assert "| detumble_time_s |" not in rep
