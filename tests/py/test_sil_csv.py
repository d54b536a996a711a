"""tools/adcs_harness/run/sil_csv.py: the runner's one-pass, bounded-memory reading of sil.csv gives the same
figures as computing them on whole columns (a plain reference written here), keeps every
peak in the plots' envelope, and does not grow with the run."""
import math
import sys
import tracemalloc

import numpy as np
import pytest
from conftest import ROOT
from adcs_harness.run import sil_csv  # noqa: E402


def reference(cols, thr, dwell, q_target):
    """The figures from whole columns, as plainly as possible."""
    t, rate = cols["t_s"], cols["rate_BO_deg_s"]
    det = None
    if thr > 0:
        for i in range(len(t)):
            if rate[i] < thr and (i == 0 or rate[i - 1] >= thr):
                j = i
                while j < len(t) and rate[j] < thr:
                    j += 1
                span = (t[j] if j < len(t) else t[-1]) - t[i]
                if span >= dwell:
                    det = float(t[i])
                    break
    u = np.unwrap(cols["u_rad"])
    period = 2 * math.pi * (t[-1] - t[0]) / (u[-1] - u[0])
    if q_target is None:
        att = cols["att_err_deg"]
    else:
        q = np.stack([cols[f"q_BO_{c}"] for c in "wxyz"], axis=1)
        att = np.degrees(2 * np.arccos(np.clip(np.abs(q @ q_target), 0, 1)))
    return {"detumble_time_s": det, "orbit_period_s": period,
            "orbits": (t[-1] - t[0]) / period, "final_attitude_error_deg": float(att[-1]),
            "max_attitude_error_last_orbit_deg": float(att[t >= t[-1] - period].max()),
            "final_rate_deg_s": float(rate[-1]), "initial_rate_deg_s": float(rate[0])}


def synthetic(n, seed=1, period=5700.0):
    rng = np.random.default_rng(seed)
    t = np.arange(n, dtype=float)
    # three dips below 0.2 deg/s: too short, long enough, and the last to the end
    rate = 1.0 + 0.1 * rng.random(n)
    for a, b in ((n // 10, n // 10 + 50), (n // 3, n // 3 + 900), (n - 700, n)):
        rate[a:b] = 0.1
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    cols = {"t_s": t, "rate_BO_deg_s": rate,
            "u_rad": np.mod(2 * math.pi * t / period, 2 * math.pi),
            "att_err_deg": 180 * rng.random(n), "other": rng.normal(size=n)}
    cols.update({f"q_BO_{c}": q[:, i] for i, c in enumerate("wxyz")})
    return cols


def write_csv(path, cols):
    names = list(cols)
    data = np.stack([cols[k] for k in names], axis=1)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        np.savetxt(f, data, delimiter=",", fmt="%.17g")


@pytest.mark.parametrize("rows", [7, 1000, sil_csv.CHUNK_ROWS])
@pytest.mark.parametrize("target", [False, True])
def test_figures_equal_whole_column_reference(tmp_path, rows, target):
    cols = synthetic(30000)
    write_csv(tmp_path / "sil.csv", cols)
    header, n, note = sil_csv.scan(tmp_path / "sil.csv")
    assert n == 30000 and note is None
    q = np.array([0.5, 0.5, -0.5, 0.5]) if target else None
    f = sil_csv.Figures(0.2, 600.0, q)
    for c in sil_csv.chunks(tmp_path / "sil.csv", header, n, rows=rows):
        f.feed(c)
    got = f.result()
    want = reference(cols, 0.2, 600.0, q)
    assert got == want
    assert got["detumble_time_s"] == 10000.0  # the second dip: 900 s >= 600 s


def test_detumble_run_reaching_the_end(tmp_path):
    cols = synthetic(5000)
    cols["rate_BO_deg_s"][: 4000] = 1.0
    cols["rate_BO_deg_s"][4000:] = 0.1
    f = sil_csv.Figures(0.2, 600.0)
    f.feed(cols)
    assert f.result()["detumble_time_s"] == 4000.0 == reference(cols, 0.2, 600.0, None)[
        "detumble_time_s"]
    f = sil_csv.Figures(0.2, 1000.0)  # 999 s below at the end: not yet
    f.feed(cols)
    assert f.result()["detumble_time_s"] is None


def test_envelope_keeps_every_peak_and_the_time_order():
    cols = synthetic(100003)
    cols["other"][55555] = 1e6  # one spike
    env = sil_csv.Envelope(100003, points=2000)
    for a in range(0, 100003, 7777):
        env.feed({k: v[a:a + 7777] for k, v in cols.items()})
    r = env.result()
    assert len(r["t_s"]) <= 2000 + env.k
    assert np.all(np.diff(r["t_s"]) >= 0) and r["t_s"][0] == 0 and r["t_s"][-1] == 100002
    for k in ("other", "att_err_deg", "rate_BO_deg_s"):
        assert r[k].max() == cols[k].max() and r[k].min() == cols[k].min(), k
    # u is sampled, not enveloped: unwrapped it still advances one turn per period
    u = np.unwrap(r["u_rad"])
    assert np.all(np.diff(u) >= 0)
    assert u[-1] - u[0] == pytest.approx(2 * math.pi * 100002 / 5700.0, rel=1e-9)


def test_short_run_is_plotted_row_for_row():
    cols = synthetic(1000)
    env = sil_csv.Envelope(1000)
    env.feed(cols)
    r = env.result()
    assert all(np.array_equal(r[k], cols[k]) for k in cols)


def _peak_bytes(path):
    header, n, _ = sil_csv.scan(path)
    tracemalloc.start()
    f, env = sil_csv.Figures(0.2, 600.0), sil_csv.Envelope(n)
    for c in sil_csv.chunks(path, header, n):
        f.feed(c)
        env.feed(c)
    f.result()
    env.result()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def test_memory_does_not_grow_with_the_run(tmp_path):
    """Allocation counts (tracemalloc), not RSS or time: independent of the machine's load.
    A run 8x longer (past the plots' point budget and many orbits) needs about the same."""
    write_csv(tmp_path / "short.csv", synthetic(3 * sil_csv.CHUNK_ROWS, period=3000.0))
    write_csv(tmp_path / "long.csv", synthetic(24 * sil_csv.CHUNK_ROWS, period=3000.0))
    short, long_ = _peak_bytes(tmp_path / "short.csv"), _peak_bytes(tmp_path / "long.csv")
    assert long_ < 1.3 * short, (short, long_)
