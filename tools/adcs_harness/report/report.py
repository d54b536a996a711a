#!/usr/bin/env python3
"""Reproduce both papers with the project's own plant (sim/plant) and firmware (firmware/app)
and write out/report/REPORT.md, its PNGs and results.json (issue 8, items 2-5).

Every number in the report comes from the run that writes it:
  1. similarity factors of paper 000's Table 2 (tools/adcs_harness/report/similarity.py);
  2. similarity by simulation: full-scale and model spacecraft, controller only (truth
     attitude), compared in tau = omega0 t;
  3. paper 000 Fig. 2: law (7) with the paper's gains (captures or not, and why), then gains
     designed on the periodic linear dynamics (Floquet), checked by a plant grid;
  4. paper 001: the 100 deg slew with H0 = (20, 0, 0) N m s, planned and flown by the
     firmware's SLEW mode (firmware/core/slew), against the time-optimal bound;
  5. the SIL run of the shipped scenario paper000_fig2;
  6. seven days of the default spacecraft (tools/adcs_harness/run/longrun.py default_7d): bounded error;
  7. a reduced default_mc Monte Carlo campaign (tools/adcs_harness/campaign/mc.py --runs MC_RUNS, the campaign's
     physics unchanged: 4 orbits each): its requirements table and plots (the full 1000-run
     campaign is `make mc CAMPAIGN=default_mc`);
  8. paper 000's ground stand flown end to end (tools/adcs_harness/report/report_stand.py): the paper's model
     gains against designed ones, the exact equation against eq. (11), the quadrature (12),
     and what the stand reproduces of the full scale through the similarity, and what not.
Every run is the SIL's single-process runner (tools/adcs_harness/run/sil_run.py --single-process); the
controller-only cases add --truth-attitude, a ground mode command, --slew-plan and --fw-stats.
Scenario variants are written to <out>/scenarios/ (the shipped sim/scenarios are read only).
Parts: tools/adcs_harness/report/report_run.py (runner and experiments), report_gains.py (gain design),
report_analysis.py, report_calc.py (figures), report_plots.py, report_md.py (prose).
Exit status 0, or 1 with a one-line message.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
from adcs_harness.report import report_md  # noqa: E402
from adcs_harness.report import report_plots  # noqa: E402
from adcs_harness.report import report_run  # noqa: E402
from adcs_harness.report.report_run import ReportError, log  # noqa: E402

SECTIONS = ("similarity", "paper000", "paper001", "sil", "longrun", "mc", "stand")
# Runs of the report's reduced default_mc: 60 full runs add 164 s on the shared 2-core
# machine (median 3.7 s per run at load 5; less on quiet cores); 60 is the smallest count with which 0.95 (the pointing requirement) can be
# demonstrated at all (59 passes of 59).
MC_RUNS = 60


def run_mc(build: Path, out: Path, runs: int, campaign: str = "default_mc", sub: str = "mc",
           prefix: str = "") -> dict:
    """Section 7: tools/adcs_harness/campaign/mc.py CAMPAIGN --runs runs into out/SUB (fresh: every number from
    this run), its report.md's requirements table and the PNGs copied next to REPORT.md
    (named PREFIX + their own name)."""
    import shutil
    d = out / sub
    shutil.rmtree(d, ignore_errors=True)
    t0 = time.monotonic()
    cmd = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "campaign" / "mc.py"), "--build", str(build), "--runs",
           str(runs), "--worst", "0", "--out", str(d), campaign]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 3):  # 3: a requirement not demonstrated (a result)
        tail = (r.stderr.strip().splitlines() or [""])[-1]
        raise ReportError(f"{campaign} campaign failed ({r.returncode}): {tail}")
    rep = (d / "report.md").read_text().splitlines()
    i = rep.index("## Requirements")
    table = []
    for ln in rep[i + 1:]:
        if ln.startswith("## "):
            break
        if ln.startswith("|"):
            table.append(ln)
    pngs = []
    for p in sorted(d.glob("mc_*.png")):
        shutil.copy(p, out / (prefix + p.name))
        pngs.append(prefix + p.name)
    import pandas as pd
    df = pd.read_parquet(d / "runs.parquet")
    return {"runs": runs, "table": table, "pngs": pngs, "wall_s": time.monotonic() - t0,
            "status": df["status"].value_counts().to_dict(), "out": d}


def run_report(build: Path, out: Path, only: set, mc_runs: int = MC_RUNS) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    for stale in list(out.glob("*.png")) + [out / "REPORT.md", out / "results.json"]:
        stale.unlink(missing_ok=True)
    R = report_run.Runner(build, out)
    t0 = time.monotonic()
    res = {"generated_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "git": subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                 text=True, cwd=ROOT).stdout.strip()}
    secs = {k: [] for k in ("factors", "similarity", "paper000", "paper001", "sil", "longrun",
                            "mc", "stand")}
    f = report_run.similarity_factors()
    res["similarity"] = f.table2()
    secs["factors"] = report_md.factors(f)
    gains = {"k_s": 0.0, "k_w": 0.0}
    if "paper000" in only or "similarity" in only:
        log("section paper000")
        p0 = report_run.run_paper000(R)
        res["paper000"] = p0["res"]
        report_plots.paper000(p0, out)
        secs["paper000"] = report_md.paper000(p0, res)
        gains = p0["res"]["designed_gains"]
    if "similarity" in only:
        log("section similarity")
        sim = report_run.run_similarity(R, f, gains)
        sim["factors"] = f
        res["similarity_run"] = sim["res"]
        report_plots.similarity(sim, out)
        secs["similarity"] = report_md.similarity_run(sim)
    if "paper001" in only:
        log("section paper001")
        p1 = report_run.run_paper001(R)
        res["paper001"] = p1["res"]
        report_plots.paper001(p1, out)
        secs["paper001"] = report_md.paper001(p1, res)
    if "sil" in only:
        log("section sil")
        s = report_run.run_sil(R)
        res["sil"] = s["res"]
        secs["sil"] = report_md.sil(s)
    if "longrun" in only:
        log("section longrun")
        lr = report_run.run_longrun(R)
        res["longrun"] = {k: v for k, v in lr.items() if k != "per_orbit"}
        res["longrun"]["worst_per_orbit_deg"] = [round(o["max_deg"], 3) for o in lr["per_orbit"]]
        secs["longrun"] = report_md.longrun(lr)
    if "mc" in only:
        log(f"section mc ({mc_runs} runs of default_mc)")
        m = run_mc(build, out, mc_runs)
        secs["mc"] = report_md.mc(m, out)
        log(f"section mc ({mc_runs} runs of paper001_mc)")
        m1 = run_mc(build, out, mc_runs, "paper001_mc", "mc_paper001", "paper001_")
        secs["mc"] += report_md.mc_paper001(m1, out)
        for key, c in (("mc", m), ("mc_paper001", m1)):
            res[key] = {"runs": c["runs"], "status": c["status"], "wall_s": round(c["wall_s"], 1),
                        "requirements": c["table"][2:]}
    if "stand" in only:
        log("section stand")
        from adcs_harness.report import report_stand
        dflt = ROOT / "sim" / "scenarios" / "default.scn"
        st = report_stand.run_stand(R, f, (R.fw_param(dflt, "magctrl.k_s"),
                                           R.fw_param(dflt, "magctrl.k_w")))
        res["stand"] = {k: v for k, v in st["res"].items()}
        res["stand"]["models"] = {k: v for k, v in st["res"]["models"].items()
                                  if not k.startswith("_")}
        report_stand.plot(st, out)
        secs["stand"] = report_stand.md(st)
    res["runs"] = R.n_runs
    res["wall_s"] = round(time.monotonic() - t0, 1)
    md = report_md.header(res)
    for k in secs:
        md += secs[k]
    md += report_md.footer(res, R.n_runs, R.wall_s)
    (out / "results.json").write_text(json.dumps(res, indent=2) + "\n")
    (out / "REPORT.md").write_text("\n".join(md) + "\n")
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="build directory (default: build)")
    ap.add_argument("--out", default="out/report", help="output directory (default: out/report)")
    ap.add_argument("--only", choices=SECTIONS, action="append",
                    help="run only these sections (repeatable; default all)")
    ap.add_argument("--mc-runs", type=int, default=MC_RUNS,
                    help=f"runs of the reduced default_mc campaign (default {MC_RUNS})")
    args = ap.parse_args(argv)
    build = Path(args.build)
    if not build.is_absolute():
        build = ROOT / build
    out = Path(args.out)
    if not out.is_absolute():
        out = ROOT / out
    try:
        res = run_report(build, out, set(args.only or SECTIONS), args.mc_runs)
    except (ReportError, OSError, ValueError, KeyError) as e:
        log(f"error: {e}")
        return 1
    except Exception as e:  # a bug here: still one line, with what it was
        log(f"internal error: {type(e).__name__}: {e}")
        return 1
    print(f"report: {out / 'REPORT.md'}, {out / 'results.json'} ({res['wall_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
