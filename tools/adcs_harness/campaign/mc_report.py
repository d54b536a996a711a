"""The report of a Monte Carlo campaign (tools/adcs_harness/campaign/mc.py): report.md and PNGs in its --out.

Per requirement the pass fraction k/n and its one-sided 95 % lower confidence bound by
Clopper-Pearson (the exact binomial bound, scipy.stats.beta.ppf(0.05, k, n - k + 1); 0 for
k = 0), the verdict "met" when that bound reaches the required probability; percentiles of
the key figures, histograms/CDFs, scatter plots against the dispersed input of largest
Spearman rank correlation, and the worst runs with the command that reproduces each.
"""
import math
from pathlib import Path

CONFIDENCE = 0.95
KEY_FIGURES = ("detumble_time_s", "final_attitude_error_deg",
               "max_attitude_error_last_orbit_deg", "final_rate_deg_s")
PERCENTILES = (1, 5, 50, 95, 99)


def lower_bound(k, n, confidence=CONFIDENCE):
    """One-sided Clopper-Pearson lower confidence bound of a binomial proportion k/n."""
    if n == 0 or k == 0:
        return 0.0
    from scipy.stats import beta
    return float(beta.ppf(1 - confidence, k, n - k + 1))


def _fmt(v):
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.4g}"


def write(c, df, timing, out, build, complete, repro, heavy=()):
    """heavy: (index, margin, directory, ok) of the runs re-run with full outputs.
    -> verdict lines (one per requirement)."""
    import numpy as np
    n = len(df)
    md = [f"# Monte Carlo campaign {c.name}", ""]
    if not complete:
        md += [f"**INTERRUPTED: {n} of {c.runs} runs finished** (the same command resumes); "
               "the figures below are of the finished runs only.", ""]
    counts = df["status"].value_counts().to_dict() if n else {}
    md += [f"Campaign `{c.path}`, base scenario `{c.scenario}`, {c.runs} runs, master seed "
           f"{c.seed}; {n} finished: " +
           (", ".join(f"{v} {k}" for k, v in sorted(counts.items())) or "none") + ".", "",
           "## Requirements", "",
           f"Pass fraction k/n and its one-sided {CONFIDENCE:.0%} lower confidence bound "
           "(Clopper-Pearson, exact binomial: scipy.stats.beta); a requirement is met when "
           "the bound reaches the required probability. A run that failed, timed out or has "
           "the figure missing counts as a miss.", "",
           "| requirement | expression | required | passed | fraction | 95 % lower bound | verdict |",
           "|---|---|---|---|---|---|---|"]
    verdicts = []
    for r in c.requirements:
        col = f"req.{r.name}"
        k = int(df[col].fillna(False).astype(bool).sum()) if n else 0
        lb = lower_bound(k, n)
        v = "met" if lb >= r.probability else "NOT DEMONSTRATED"
        md.append(f"| {r.name} | `{r.expr.text}` | {r.probability:g} | {k}/{n} | "
                  f"{(k / n if n else 0):.4f} | {lb:.4f} | {v} |")
        verdicts.append(f"requirement {r.name}: {k}/{n} passed, 95 % lower bound {lb:.4f} "
                        f"vs {r.probability:g}: {v}")
    figs = [f for f in (c.figures or KEY_FIGURES) if f in df.columns]
    md += ["", "## Key figures", "", "| figure | runs | " +
           " | ".join(f"p{p}" for p in PERCENTILES) + " | max |",
           "|---|---|" + "---|" * (len(PERCENTILES) + 1)]
    for f in figs:
        x = df[f].astype(float).dropna().to_numpy()
        cells = [_fmt(float(np.percentile(x, p))) if len(x) else "n/a" for p in PERCENTILES]
        md.append(f"| {f} | {len(x)} | " + " | ".join(cells) +
                  f" | {_fmt(float(x.max())) if len(x) else 'n/a'} |")
    inputs = [col for col in c.columns() if col in df.columns and not col.endswith(".active")]
    pngs = _plots(df, figs, inputs, Path(out))
    if pngs:
        md += ["", "## Plots", ""] + [f"![{p}]({p})" for p in pngs]
    md += ["", "## Worst runs", "",
           "Runs that did not pass, then the largest figures; each line re-runs the run alone, "
           "bit for bit, with all its outputs.", ""]
    worst = df[df["status"] != "ok"].head(10) if n else df
    rank = figs[0] if figs else None
    if rank and len(worst) < 10 and n:
        rest = df[df["status"] == "ok"].sort_values(rank, ascending=False, na_position="first")
        import pandas as pd
        worst = pd.concat([worst, rest.head(10 - len(worst))])
    for _, row in worst.iterrows():
        md.append(f"- run {int(row['index'])}: {row['status']}"
                  + (f" ({row['error']})" if isinstance(row.get("error"), str) else "")
                  + (f", {rank} = {_fmt(row.get(rank))}" if rank else ""))
        md.append(f"  `{repro(int(row['index']), int(row['seed']))}`")
    if heavy:
        r0 = c.requirements[0]
        md += ["", f"The {len(heavy)} runs of smallest margin of requirement {r0.name} "
               f"(`{r0.expr.text}`), re-run with every output (sil.csv, sim log, plots):", ""]
        for i, m, d, ok in heavy:
            ms = "none (figure missing or run failed)" if m == -math.inf else _fmt(m)
            md.append(f"- run {i}: margin {ms} -> `{Path(d).relative_to(out)}/`"
                      + ("" if ok else " (the re-run failed: see its directory)"))
    if n and timing is not None and "run_wall_s" in timing:
        w = timing["run_wall_s"].astype(float).dropna()
        if len(w):
            md += ["", f"Wall time per run: median {w.median():.2f} s, max {w.max():.2f} s "
                   "(timing.parquet)."]
    tmp = Path(out) / ".report.md.tmp"
    tmp.write_text("\n".join(md) + "\n")
    tmp.replace(Path(out) / "report.md")
    return verdicts


def _plots(df, figs, inputs, out):
    """Histogram + CDF per key figure, and its scatter against the input of largest |Spearman
    rank correlation| -> the PNG names."""
    if len(df) < 2 or not figs:
        return []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from scipy.stats import spearmanr
    names = []
    for f in figs:
        y = df[f].astype(float)
        ok = y.notna()
        if ok.sum() < 2:
            continue
        best, rho_best = None, 0.0
        for col in inputs:
            x = df[col].astype(float)
            m = ok & x.notna()
            if m.sum() < 3 or x[m].nunique() < 2 or y[m].nunique() < 2:
                continue
            rho = spearmanr(x[m], y[m]).statistic
            if np.isfinite(rho) and abs(rho) > abs(rho_best):
                best, rho_best = col, float(rho)
        fig, ax = plt.subplots(1, 3 if best else 2, figsize=(13 if best else 9, 3.6))
        ax[0].hist(y[ok], bins=min(50, max(5, int(ok.sum() ** 0.5))))
        ax[0].set_xlabel(f)
        ax[0].set_ylabel("runs")
        s = np.sort(y[ok].to_numpy())
        ax[1].step(s, np.arange(1, len(s) + 1) / len(s), where="post")
        ax[1].set_xlabel(f)
        ax[1].set_ylabel("CDF")
        if best:
            m = ok & df[best].notna()
            ax[2].scatter(df[best][m].astype(float), y[m], s=8)
            ax[2].set_xlabel(best)
            ax[2].set_ylabel(f)
            ax[2].set_title(f"Spearman rho = {rho_best:.2f} (largest of the inputs)")
        fig.tight_layout()
        name = f"mc_{f}.png"
        fig.savefig(out / name, dpi=90)
        plt.close(fig)
        names.append(name)
    return names
