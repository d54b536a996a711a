#!/usr/bin/env python3
"""Closed-loop PIL: fly a scenario with the flight image on QEMU's netduinoplus2 (sil_run.py
--pil) and with the host build (sil_run.py --single-process), and print the two side by
side: mode transitions, detumble time, final attitude error, slew time and peak voltage,
the largest command difference over the first 600 s, and what the target measured on itself.

  tools/adcs_harness/pil/pil_loop.py SCENARIO [--duration-s S] [--out DIR] [--build DIR] [--reset-at-s T]

Acceptance (issue 14), checked and printed: the same mode sequence; transition times within
one cycle over the first 600 s; detumble time within 2 %; final attitude errors within
0.5 deg.  Exit 0 when all hold, 1 when one fails (the table says which), 2 on bad usage, 3
when a run itself failed.  Outputs: DIR/pil (the PIL run: sil.csv, summary.json, PNGs,
pil_stats.csv, qemu.log), DIR/sil (the host run), DIR/compare.json."""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
SIL_RUN = ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"
CMD_WINDOW_S = 600.0


class PilError(Exception):
    def __init__(self, msg, status=3):
        super().__init__(msg)
        self.status = status


def run(scenario, out, build, duration_s, pil, reset_at_s=None, quiet=True):
    cmd = [sys.executable, str(SIL_RUN), scenario, "--build", str(build), "--out", str(out), "--can",
           "--timeout-s", "30"]
    cmd += ["--pil"] if pil else ["--single-process"]
    if duration_s is not None:
        cmd += ["--duration-s", str(duration_s)]
    if reset_at_s is not None:
        cmd += ["--pil-reset-at-s", str(reset_at_s)]
    if quiet:
        cmd += ["--quiet"]
    r = subprocess.run(cmd)
    if r.returncode != 0:
        raise PilError(f"the {'PIL' if pil else 'SIL'} run of {scenario} failed (exit {r.returncode}); "
                       f"its outputs are in {out}")
    return json.loads((out / "summary.json").read_text()), json.loads((out / "run_stats.json").read_text())


def load_cmds(path, t_max):
    """t -> (pwm x3, wheel voltage x3) of the CSV rows up to t_max."""
    import numpy as np
    with path.open() as f:
        head = f.readline().strip().split(",")
    a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    c = {k: i for i, k in enumerate(head)}
    keep = a[:, c["t_s"]] <= t_max
    cols = [c[k] for k in ("fw_pwm_x", "fw_pwm_y", "fw_pwm_z", "fw_wheel_voltage_x_V",
                           "fw_wheel_voltage_y_V", "fw_wheel_voltage_z_V")]
    return a[keep][:, c["t_s"]], a[keep][:, cols]


def transitions(stats):
    return [(m["from"], m["to"], m["t_s"]) for m in stats.get("mode_transitions", [])]


def slew_figures(stats):
    """Slew time (SLEW entered -> left) and the peak wheel voltage."""
    tr = transitions(stats)
    t_in = next((t for f, to, t in tr if to == 3), None)
    t_out = next((t for f, to, t in tr if f == 3 and t_in is not None and t > t_in), None)
    return (t_out - t_in if t_in is not None and t_out is not None else None), stats.get("max_abs_voltage_V")


def compare(pil_sum, pil_st, sil_sum, sil_st, pil_csv, sil_csv, period_s):
    import numpy as np
    tp, ts = transitions(pil_st), transitions(sil_st)
    same_seq = [(f, t) for f, t, _ in tp] == [(f, t) for f, t, _ in ts]
    early = [(a[2], b[2]) for a, b in zip(tp, ts) if max(a[2], b[2]) <= CMD_WINDOW_S]
    dt_max = max((abs(a - b) for a, b in early), default=0.0)
    det_p, det_s = pil_sum.get("detumble_time_s"), sil_sum.get("detumble_time_s")
    det_rel = abs(det_p - det_s) / det_s if det_p is not None and det_s else (0.0 if det_p == det_s else None)
    err_p, err_s = pil_sum["final_attitude_error_deg"], sil_sum["final_attitude_error_deg"]
    t1, c1 = load_cmds(pil_csv, CMD_WINDOW_S)
    t2, c2 = load_cmds(sil_csv, CMD_WINDOW_S)
    n = min(len(t1), len(t2))
    if n == 0 or not np.array_equal(t1[:n], t2[:n]):
        raise PilError("the PIL and SIL CSV rows are not on the same times")
    d = np.abs(c1[:n] - c2[:n])
    k = int(np.argmax(d.max(axis=1))) if n else 0
    slew_p, slew_s = slew_figures(pil_st), slew_figures(sil_st)
    checks = {
        "same mode sequence": same_seq,
        "transition times within 1 cycle (first 600 s)": dt_max <= period_s + 1e-6,
        "detumble time within 2 %": det_rel is not None and det_rel <= 0.02,
        "final attitude error within 0.5 deg": abs(err_p - err_s) <= 0.5,
    }
    return {
        "mode_transitions": {"pil": tp, "sil": ts},
        "transition_dt_max_s": dt_max,
        "detumble_time_s": {"pil": det_p, "sil": det_s, "rel_diff": det_rel},
        "final_attitude_error_deg": {"pil": err_p, "sil": err_s},
        "slew_time_s": {"pil": slew_p[0], "sil": slew_s[0]},
        "peak_wheel_voltage_V": {"pil": slew_p[1], "sil": slew_s[1]},
        "command_diff_first_600s": {"pwm_max": float(d[:, :3].max()) if n else 0.0,
                                    "voltage_max_V": float(d[:, 3:].max()) if n else 0.0,
                                    "at_t_s": float(t1[k]) if n else None},
        "target": pil_sum.get("target"),
        "checks": checks,
    }


def fmt(v, spec="{:.4g}"):
    return "-" if v is None else spec.format(v) if isinstance(v, (int, float)) else str(v)


def print_table(name, c, names):
    print(f"\nclosed-loop PIL vs SIL: {name}")
    print(f"  {'':44s} {'PIL (STM32F405 image)':>24s} {'SIL (host build)':>18s}")
    tp, ts = c["mode_transitions"]["pil"], c["mode_transitions"]["sil"]
    for i in range(max(len(tp), len(ts))):
        a = tp[i] if i < len(tp) else None
        b = ts[i] if i < len(ts) else None
        lab = f"{names[(a or b)[0]]} -> {names[(a or b)[1]]}"
        print(f"  {'transition ' + lab:44s} {fmt(a and a[2], '{:.1f} s'):>24s} {fmt(b and b[2], '{:.1f} s'):>18s}")
    for key, lab, unit in (("detumble_time_s", "detumble time", " s"),
                           ("final_attitude_error_deg", "final attitude error", " deg"),
                           ("slew_time_s", "slew time", " s"),
                           ("peak_wheel_voltage_V", "peak wheel voltage", " V")):
        print(f"  {lab:44s} {fmt(c[key]['pil'], '{:.4g}' + unit):>24s} {fmt(c[key]['sil'], '{:.4g}' + unit):>18s}")
    cd = c["command_diff_first_600s"]
    print(f"  {'largest command difference, first 600 s':44s} "
          f"{'PWM ' + fmt(cd['pwm_max']) + ', ' + fmt(cd['voltage_max_V']) + ' V at t = ' + fmt(cd['at_t_s'], '{:.1f} s'):>43s}")
    tg = c.get("target")
    if tg:
        ins = tg["insns_per_cycle"]
        print(f"  {'target: instructions per cycle':44s} mean {ins['mean']:.0f}, p99 {ins['p99']:.0f}, max {ins['max']:.0f}")
        print(f"  {'target: stack high-water mark':44s} {tg['stack_used_bytes']} B; overruns {tg['overruns']}, "
              f"bad frames {tg['frames_bad']}, boots {tg['boots']}")
        lk = tg.get("link")
        if lk:
            fb, pc = lk["frame_bytes"], lk["per_cycle_bytes"]
            print(f"  {'link frames [B]':44s} " + ", ".join(f"{k} {v}" for k, v in fb.items()))
            print(f"  {'link bytes per cycle':44s} USART1 {pc['usart1_to_board']:.0f} in / {pc['usart1_from_board']:.0f} out, "
                  f"USART2 (SLCAN) {pc['usart2_to_board']:.0f} in / {pc['usart2_from_board']:.0f} out")
    for k, ok in c["checks"].items():
        print(f"  [{'ok' if ok else 'FAIL'}] {k}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", help="scenario name (sim/scenarios/<name>.scn) or path")
    ap.add_argument("--duration-s", type=float, help="fly only this long (default: the scenario's)")
    ap.add_argument("--out", help="output directory (default: out/pil-<scenario>)")
    ap.add_argument("--build", default="build", help="build directory (default: build)")
    ap.add_argument("--reset-at-s", type=float, metavar="T",
                    help="reset the board (restart the emulator) once at simulated time T")
    ap.add_argument("--no-check", action="store_true",
                    help="print the comparison but exit 0 even when an acceptance check fails")
    args = ap.parse_args(argv)
    try:
        name = Path(args.scenario).stem
        out = Path(args.out) if args.out else ROOT / "out" / f"pil-{name}"
        from adcs_harness.run import adcs_io
        io = adcs_io.load(args.build)
        pil_sum, pil_st = run(args.scenario, out / "pil", args.build, args.duration_s, True, args.reset_at_s)
        sil_sum, sil_st = run(args.scenario, out / "sil", args.build, args.duration_s, False)
        period = float(pil_st.get("fw_period_s", 0.1))
        c = compare(pil_sum, pil_st, sil_sum, sil_st, out / "pil" / "sil.csv", out / "sil" / "sil.csv", period)
        c["scenario"] = name
        c["reset_at_s"] = args.reset_at_s
        (out / "compare.json").write_text(json.dumps(c, indent=2) + "\n")
        print_table(name, c, io.mode_names)
        print(f"\noutputs: {out}/pil (PIL run), {out}/sil (SIL run), {out}/compare.json")
        return 0 if args.no_check or all(c["checks"].values()) else 1
    except PilError as e:
        print(f"[pil_loop] {e}", file=sys.stderr)
        return e.status
    except KeyboardInterrupt:
        print("[pil_loop] interrupted; the finished runs' outputs are kept", file=sys.stderr)
        return 5


if __name__ == "__main__":
    sys.exit(main())
