#!/usr/bin/env python3
"""Run one SIL scenario end to end: the plant process (time authority) and the firmware host
process (and, with --live-log, an LCM logger), in lockstep over LCM.

By default the three run inside a private network namespace (unshare -n; lo up, multicast
on lo, 224.0.0.0/4 routed to lo) so LCM's UDP multicast never leaves the process group.
--host-net uses the host network instead (so lcm-spy can watch live); --single-process runs
plant and firmware in one executable over LCM's memq:// provider (fastest; no live log).

Outputs in out/<scenario>/:
  sil_sim.lcmlog  the plant's log, event timestamps = simulated time [us], one copy of every
                  exchanged message in lockstep order: byte-identical for the same scenario,
                  seed and firmware (also across transports)
  sil_live.lcmlog (--live-log, two-process runs only) lcm-logger's capture of the live bus
                  (wall-clock timestamps, best effort; it duplicates the sim log, so it is
                  off by default: a default run wrote 430 MB with it); both logs replay with
                  lcm-logplayer
  sil.csv         main signals every --csv-every firmware cycles (byte-identical like above)
  run_stats.json  the plant's own accounting; summary.json  the run's figures; *.png  plots
  slew_plan.json, fw_stats.json  (--slew-plan, --fw-stats, single process) the firmware's
                  slew plan and its own accounting of the run (cycles per mode, law
                  saturation, counters, mode events)
The run writes into a fresh directory beside --out (<out>.partial-<pid>) and moves its
files into --out only at the end, each replacing the previous run's file of that name (other
files in --out stay); a run refused before it starts (bad scenario or options) touches
nothing in --out and writes its summary (status "rejected") to <out>.rejected.json.  A lock
file <out>.lock holds the running runner's pid: a second run into the same --out is refused
(a lock whose pid is gone is stale and taken over).

summary.json always has "status" (ok, failed, interrupted) and "error" (null or the one line
printed); a value that is not a finite number (NaN, Inf) is written as null and its key is
listed in "non_finite".

Exit status:
  0    success
  1    internal error
  2    bad option or scenario (nothing run, --out untouched)
  3    a process stopped answering (lockstep timeout; a stopped (SIGSTOP) process included)
  4    the outputs could not be written (output directory not creatable, disk full)
  6    lockstep protocol violation, or messages not from this run (another run's, forged,
       undecodable) seen and rejected: summary.json has the counts by channel
  7    --out is in use by another run (its lock file names the pid)
  8    a SIL process was killed by a signal (its outputs end at the last whole row)
  130  interrupted by SIGINT (Ctrl-C), 143 by SIGTERM: the run stopped at a cycle boundary,
       every output is complete up to the last whole cycle, summary.json says
       "status": "interrupted" with the simulated time reached
"""
import argparse
import csv as csv_mod
import errno
import io as io_mod
import json
import math
import os
import re
import shutil
import secrets
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
from adcs_harness.run import adcs_io  # noqa: E402  (mode names from firmware/hal/adcs_io.h, via the build)

SCENARIO_DIR = ROOT / "sim" / "scenarios"
NETNS_ENV = "ADCS_SIL_IN_NETNS"
NETNS_SETUP = ["ip link set lo up", "ip link set lo multicast on",
               "ip route add 224.0.0.0/4 dev lo"]

LCM_GROUP_URL = "udpm://239.255.76.67:7667?ttl=0"  # LCM's default
LIVE_LOG_URL = LCM_GROUP_URL + "&recv_buf_size=4194304"

EXIT_MEANING = {
    1: "internal error",
    2: "bad option or scenario",
    3: "the other process stopped answering (lockstep timeout)",
    4: "could not write the outputs",
    5: "stopped by a signal",
    6: "lockstep protocol violation or messages not from this run",
    130: "interrupted by SIGINT",
    143: "interrupted by SIGTERM",
}
EXIT_BUSY = 7
EXIT_KILLED = 8
EXIT_IO = 4


class Stop:
    """SIGINT/SIGTERM to the runner: remembered (the first one), forwarded to the process that
    owns the run's time (the plant, the single-process runner, or the runner re-started inside
    the namespace), never a KeyboardInterrupt.  The children run in their own process groups,
    so a Ctrl-C to the terminal's group reaches them only through here, once, in order."""

    sig = 0
    target = None  # the Popen to forward to

    @classmethod
    def install(cls):
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, cls._on)

    @classmethod
    def _on(cls, signum, frame):
        if not cls.sig:
            cls.sig = signum
        cls.forward()

    @classmethod
    def forward(cls):
        p = cls.target
        if cls.sig and p is not None and p.poll() is None:
            try:
                p.send_signal(cls.sig)
            except OSError:
                pass

    @classmethod
    def set_target(cls, p):
        cls.target = p
        cls.forward()  # a signal that came before the child existed

    @classmethod
    def status(cls):
        return 128 + cls.sig if cls.sig else 0


class SilError(Exception):
    """A run that failed, with the message for the user and the exit status."""

    def __init__(self, msg, status=1):
        super().__init__(msg)
        self.status = status


def proc_state(p):
    """The kernel's state letter of a child (T = stopped, e.g. SIGSTOP), or None."""
    if p is None or p.poll() is not None:
        return None
    try:
        stat = Path(f"/proc/{p.pid}/stat").read_text()
        return stat[stat.rindex(")") + 2]
    except (OSError, ValueError, IndexError):
        return None


class StoppedWatch:
    """A child that stays stopped (state T: SIGSTOP, SIGTSTP) longer than limit_s fails the
    run with a message naming it (without this the runner would wait for it for ever)."""

    def __init__(self, limit_s):
        self.limit_s = limit_s
        self.since = {}

    def check(self, who, p):
        if proc_state(p) == "T":
            t0 = self.since.setdefault(who, time.monotonic())
            if time.monotonic() - t0 >= self.limit_s:
                raise SilError(f"the {who} process (pid {p.pid}) has been stopped (SIGSTOP/"
                               f"SIGTSTP) for {self.limit_s:.0f} s; run ended", 3)
        else:
            self.since.pop(who, None)


def log(msg):
    print(f"[sil_run] {msg}", file=sys.stderr, flush=True)


def resolve_scenario(arg):
    """Name in sim/scenarios or a path -> (name, Path).  Raises SilError(status 2)."""
    p = Path(arg)
    if arg.endswith(".scn") or "/" in arg:
        if not p.exists():
            raise SilError(f"scenario file not found: {arg}", 2)
        if p.is_dir():
            raise SilError(f"scenario {arg} is a directory, not a scenario file", 2)
        if not p.is_file():
            raise SilError(f"scenario {arg} is not a regular file (a device, FIFO or socket)", 2)
        try:
            raw = p.read_bytes()
        except OSError as e:
            raise SilError(f"cannot read scenario {arg}: {e.strerror}", 2)
        try:
            raw.decode("utf-8")
        except UnicodeDecodeError as e:
            line = raw[:e.start].count(b"\n") + 1
            raise SilError(f"scenario {arg} line {line}: not UTF-8 text (byte 0x{raw[e.start]:02x} "
                           f"at offset {e.start})", 2)
        return p.stem, p.resolve()
    cand = SCENARIO_DIR / f"{arg}.scn"
    if cand.is_file():
        return arg, cand
    known = sorted(x.stem for x in SCENARIO_DIR.glob("*.scn"))
    raise SilError(f"unknown scenario '{arg}'; known: {', '.join(known) or '(none)'} "
                   f"(or give a path to a .scn file)", 2)


def binaries(build, standin, standin_fw=False, single=False, pil=False):
    real = Path(build) / "host" / "sil"
    stand = Path(build) / "host" / "sil-standin"
    bins = {"plant": (stand if standin else real) / "adcs_plant",
            "fw": (stand if standin or standin_fw else real) / "adcs_fw",
            "single": real / "adcs_pil1" if pil else (stand if standin else real) / "adcs_sil1",
            "elf": Path(build) / "arm-m4f" / PIL_ELF_NAME}
    need = (["single", "elf"] if pil else ["single"]) if single else ["plant", "fw"]
    missing = [str(bins[k]) for k in need if not bins[k].exists()]
    if missing:
        raise SilError("not built: " + ", ".join(missing) + " (run make sil / make _sil-bins)")
    return bins


PIL_ELF_NAME = "adcs_flight_stm32f4_pil.elf"  # mk/flight.mk: the flight image with the PIL link


def pil_env(args, bins, out):
    """The PIL backend's settings (sim/pil_host/fw_backend_pil.c)."""
    env = dict(os.environ, ADCS_PIL_ELF=str(bins["elf"]), ADCS_PIL_LOG=str(out / "qemu.log"),
               ADCS_PIL_STATS=str(out / "pil_stats.csv"), ADCS_PIL_TIMEOUT_S=str(args.timeout_s))
    if args.pil_reset_at_s is not None:
        env["ADCS_PIL_RESET_AT_S"] = str(args.pil_reset_at_s)
    return env


def in_namespace_cmd(argv):
    """The command that re-runs argv inside a fresh network namespace."""
    setup = "; ".join(NETNS_SETUP)
    inner = " ".join(_shq(a) for a in argv)
    return ["unshare", "-n", "bash", "-c", f"set -e; {setup}; exec {inner}"]


def _shq(s):
    return "'" + str(s).replace("'", "'\\''") + "'"


def stop_proc(p, sig=signal.SIGTERM, wait_s=3.0):
    if p is None or p.poll() is not None:
        return
    try:
        p.send_signal(sig)
        p.send_signal(signal.SIGCONT)  # a stopped process acts on the signal only once resumed
        p.wait(timeout=wait_s)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()


def lcm_tool(name):
    """The lcm wheel's native tool (the .venv/bin wrappers are Python scripts that run it as
    a child: a signal to the wrapper would orphan the real logger)."""
    import lcm
    exe = Path(lcm.__file__).resolve().parent.parent / "bin" / name
    return exe if exe.exists() else Path(sys.executable).parent / name


def wait_logger_idle(path, quiet_s=0.5, max_s=30.0):
    """lcm-logger receives and writes behind the run: stop it only once its file has stopped
    growing (it flushes every 100 ms), so the live log holds the end of the run too."""
    t_end = time.monotonic() + max_s
    last, since = -1, time.monotonic()
    while time.monotonic() < t_end:
        size = path.stat().st_size if path.exists() else 0
        now = time.monotonic()
        if size != last:
            last, since = size, now
        elif now - since >= quiet_s:
            return
        time.sleep(0.05)


def describe_rc(who, rc):
    if rc is None:
        return f"{who}: still running"
    if rc == "stopped":
        return f"{who}: stopped (SIGSTOP/SIGTSTP), ended by the runner"
    if rc == "hung":
        return f"{who}: still running after the plant ended (hung), ended by the runner"
    if rc < 0:
        return f"{who}: killed by signal {-rc} ({signal.Signals(-rc).name})"
    return f"{who}: exit {rc}" + (f" ({EXIT_MEANING[rc]})" if rc in EXIT_MEANING else "")


def ground_args(args, out):
    """The single-process runner's ground-segment options."""
    ground = [a for c in args.command_mode for a in ("--command-mode", c)]
    if args.slew_plan:
        ground += ["--plan", str(out / "slew_plan.json")]
    if args.fw_stats:
        ground += ["--fw-stats", str(out / "fw_stats.json")]
    if args.through_end:
        ground += ["--through-end"]
    return ground


def run_processes(args, name, scn, out, bins):
    """Start the processes, wait, return (plant_rc, fw_rc, wall_s)."""
    common = ["--scenario", str(scn), "--out", str(out), "--name", name,
              "--csv-every", str(args.csv_every), "--sim-log-every", str(args.sim_log_every),
              "--timeout-s", str(args.timeout_s)]
    # The run identifier in every lockstep message: random per two-process run (another run
    # or a forger on the same network is rejected), 0 in one process (memq reaches no other
    # process) unless given.  The sim log writes it as 0 either way.
    run_id = args.run_id if args.run_id is not None else (
        0 if args.single_process else secrets.randbits(62) + 1)
    common += ["--run-id", str(run_id)]
    if args.seed is not None:
        common += ["--seed", str(args.seed)]
    if args.duration_s is not None:
        common += ["--duration-s", str(args.duration_s)]
    if not args.quiet:
        common += ["--progress"]
    if args.can:
        common += ["--can"]
    if args.truth_attitude:
        common += ["--truth-attitude"]
    if args.no_sim_log:
        common += ["--no-sim-log"]
    if args.direct:
        common += ["--transport", "direct"]
    if args.no_helpers and args.single_process:
        common += ["--no-helpers"]
    ground = ground_args(args, out)
    common += ground
    t0 = time.monotonic()
    watch = StoppedWatch(max(2.0, 2.0 * args.timeout_s))
    if Stop.sig:
        raise SilError("interrupted before the run started", Stop.status())
    if args.single_process:
        env = pil_env(args, bins, out) if args.pil else None
        single = subprocess.Popen([str(bins["single"]), *common], env=env, process_group=0)
        try:
            Stop.set_target(single)
            while single.poll() is None:
                watch.check("adcs_sil1", single)
                time.sleep(0.05)
            return single.returncode, single.returncode, time.monotonic() - t0
        finally:
            Stop.set_target(None)
            stop_proc(single, signal.SIGKILL)

    logger = fw = plant = None
    live = out / "sil_live.lcmlog"
    try:
        if args.live_log:
            # A large socket buffer: the lockstep runs at tens of thousands of messages per
            # second and the logger must not fall behind (it is best effort, UDP).
            logger = subprocess.Popen([str(lcm_tool("lcm-logger")), "-q", "-f",
                                       "-l", LIVE_LOG_URL, str(live)],
                                      stdout=subprocess.DEVNULL, process_group=0)
            # Wait until the logger records: publish a probe (channel ADCS_SIL_PROBE, also in
            # the live log) until its file grows; it flushes every 100 ms.
            import lcm as lcm_py
            probe = lcm_py.LCM()
            t_end = time.monotonic() + 10.0
            while time.monotonic() < t_end and logger.poll() is None and not Stop.sig:
                probe.publish("ADCS_SIL_PROBE", b"sil_run: logger ready?")
                if live.exists() and live.stat().st_size > 0:
                    break
                time.sleep(0.02)
            del probe
            if Stop.sig:
                raise SilError("interrupted before the run started", Stop.status())
            if logger.poll() is not None or not live.exists() or live.stat().st_size == 0:
                raise SilError("lcm-logger did not start recording within 10 s "
                               f"({describe_rc('lcm-logger', logger.poll())})")
        fw_cmd = [str(bins["fw"]), "--scenario", str(scn), *(["--can"] if args.can else []),
                  "--run-id", str(run_id), *args.fw_arg]
        # Own process groups: a Ctrl-C reaches the plant only through Stop (the plant stops
        # at a cycle boundary and sends the end-of-run sample; the firmware ends on it).
        fw = subprocess.Popen(fw_cmd, env=dict(os.environ), process_group=0)
        if Stop.sig:
            raise SilError("interrupted before the run started", Stop.status())
        plant = subprocess.Popen([str(bins["plant"]), *common], process_group=0)
        Stop.set_target(plant)
        # Watch both: a firmware that dies ends the run now, not after the plant's timeout.
        said = False
        while plant.poll() is None:
            if fw.poll() is not None and fw.returncode != 0 and not said:
                log(f"the firmware process ended early ({describe_rc('firmware', fw.returncode)}); "
                    "the plant will stop at its lockstep timeout")
                said = True
            watch.check("plant", plant)
            time.sleep(0.05)
        plant_rc = plant.wait()
        if logger is not None:
            wait_logger_idle(live)
        try:
            fw_rc = fw.wait(timeout=5.0 if plant_rc == 0 or Stop.sig else 0.5)
        except subprocess.TimeoutExpired:
            stopped = proc_state(fw) == "T"
            stop_proc(fw)
            fw_rc = "stopped" if stopped else "hung"  # ended by the runner, not killed by others
        return plant_rc, fw_rc, time.monotonic() - t0
    finally:
        Stop.set_target(None)
        stop_proc(plant, signal.SIGINT)
        stop_proc(fw)
        stop_proc(logger, signal.SIGTERM)


def pil_target_stats(path):
    """What the flight image measured on itself (pil_stats.csv, one row per cycle)."""
    import numpy as np
    if not path.exists():
        return None
    rows = list(csv_mod.DictReader(path.open()))
    if not rows:
        return None
    ins = np.array([float(r["insns"]) for r in rows])
    last = rows[-1]
    return {"cycles": len(rows),
            "insns_per_cycle": {"mean": float(ins.mean()), "p99": float(np.percentile(ins, 99)),
                                "max": float(ins.max())},
            "stack_used_bytes": max(int(r["stack_used"]) for r in rows),
            **{k: int(last[k]) for k in ("overruns", "frames_bad", "junk_bytes", "seq_gaps",
                                          "slcan_errors", "can_wait_short", "boots")},
            "link": (json.loads((path.parent / "pil_link.json").read_text())
                     if (path.parent / "pil_link.json").exists() else None)}


def check_scenario(args, bins, scn, ground=()):
    """Both sides load and validate the scenario (and the single-process runner its ground
    options) before anything starts, so a bad file is one clear message (file, line, key)
    and exit status 2."""
    checks = [[str(bins["single"]), "--scenario", str(scn), "--check", *ground]] \
        if args.single_process else [[str(bins["plant"]), "--scenario", str(scn), "--check"],
                                     [str(bins["fw"]), "--scenario", str(scn), "--check"]]
    with tempfile.TemporaryDirectory(prefix="adcs-pil-check-") as tmp:
        env = pil_env(args, bins, Path(tmp)) if args.pil else None
        for cmd in checks:
            r = subprocess.run(cmd, capture_output=True, text=True, env=env)
            if Stop.sig:  # the check saw the terminal's Ctrl-C too: not a scenario fault
                raise SilError(f"interrupted by {signal.Signals(Stop.sig).name} while "
                               "checking the scenario; nothing run", Stop.status())
            if r.returncode != 0:
                msg = r.stderr.strip() or f"exit {r.returncode}"
                raise SilError(("scenario or options rejected: " if ground else
                                "scenario rejected: ") + msg, 2)


def fw_param(bins, scn, name):
    """The firmware's effective value of a parameter (defaults + the scenario's fw.*)."""
    exe = bins["fw"] if bins["fw"].exists() else None
    if exe is None:
        return None
    r = subprocess.run([str(exe), "--scenario", str(scn), "--print-param", name],
                       capture_output=True, text=True)
    try:
        return float(r.stdout.strip()) if r.returncode == 0 else None
    except ValueError:
        return None


# ---------------------------------------------------------------------------------------
# Summary from the CSV and the plant's run_stats.json
def load_csv(path):
    """sil.csv -> {column: array} of its whole rows, or None (tools/adcs_harness/run/plot_sil.py, report)."""
    return load_csv_whole(path)[0]


def load_csv_whole(path):
    """sil.csv -> ({column: array} or None, note or None).  Whole rows only: a last row cut
    short (the process writing it was killed) is left out and the note says so.  The whole
    file in memory: the runner itself uses read_run_csv."""
    import numpy as np
    from adcs_harness.run import sil_csv
    header, n_rows, note = sil_csv.scan(path)
    if header is None or n_rows == 0:
        return None, note
    try:
        parts = list(sil_csv.chunks(path, header, n_rows))
    except sil_csv.DamagedCsv as e:
        return None, str(e)
    return {h: np.concatenate([p[h] for p in parts]) for h in header}, note


def read_run_csv(path, figures, plot, extra=None):
    """One pass over sil.csv in bounded memory: the rows fed to figures (sil_csv.Figures)
    and to extra (a ground stand's stand_run.Series, or None) and, if plot, reduced for the
    plots -> (plot data or None, note or None)."""
    from adcs_harness.run import sil_csv
    header, n_rows, note = sil_csv.scan(path)
    if header is None or n_rows == 0:
        return None, note
    env = sil_csv.Envelope(n_rows) if plot else None
    try:
        for c in sil_csv.chunks(path, header, n_rows):
            figures.feed(c)
            if extra is not None:
                extra.feed(c)
            if env is not None:
                env.feed(c)
    except (sil_csv.DamagedCsv, KeyError) as e:
        figures.__init__(figures.thr, figures.dwell, figures.q_target)  # no figures
        if extra is not None:
            extra.__init__(extra.stand)
        return None, (str(e) if isinstance(e, sil_csv.DamagedCsv)
                      else f"sil.csv has no column {e}")
    return (env.result() if env is not None else None), note


_NONFINITE_TOKEN = re.compile(r"(?<![\w.])-?(nan|inf|infinity)(?![\w.])", re.IGNORECASE)


def read_json_lenient(path):
    """A JSON file that may hold C's nan/inf tokens (printf of a non-finite double): those
    become None -> (obj, whether any did).  Raises SilError if the file is not JSON even so."""
    text = path.read_bytes().decode("utf-8", errors="replace")
    try:
        return json.loads(text), False
    except ValueError:
        pass
    try:
        return json.loads(_NONFINITE_TOKEN.sub("null", text)), True
    except ValueError as e:
        raise SilError(f"{path.name} is not valid JSON ({e}); the plant wrote it incompletely", 1)


def finite(obj, where="", bad=None):
    """obj with every non-finite float replaced by None; their keys appended to bad."""
    if isinstance(obj, dict):
        return {k: finite(v, f"{where}.{k}" if where else str(k), bad) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite(v, f"{where}[{i}]", bad) for i, v in enumerate(obj)]
    if isinstance(obj, float) and not math.isfinite(obj):
        if bad is not None:
            bad.append(where)
        return None
    return obj


def write_json(path, obj):
    """Valid JSON whatever the numbers: NaN/Inf written as null and listed in "non_finite".
    Written to a temporary name and renamed, so a full disk never leaves half a file."""
    bad = []
    clean = finite(obj, bad=bad)
    if bad and isinstance(clean, dict):
        clean["non_finite"] = bad
    data = (json.dumps(clean, indent=2, allow_nan=False) + "\n").encode()
    tmp = path.with_name(path.name + ".tmp")
    try:
        if path.exists() and path.stat().st_size >= len(data):
            # In place over the space reserved for it (reserve_json): works on a full disk.
            with open(path, "r+b") as f:
                f.write(data)
                f.truncate()
        else:
            tmp.write_bytes(data)
            os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise SilError(f"cannot write {path}: {e.strerror}", EXIT_IO)
    return clean


def reserve_json(path, obj, size=65536):
    """obj as JSON padded with blanks to size bytes: the space summary.json is later written
    into, so that a run that fills the disk still says so in its summary."""
    data = (json.dumps(obj, indent=2) + "\n").encode()
    try:
        path.write_bytes(data + b" " * max(0, size - len(data)))
    except OSError as e:
        raise SilError(f"cannot write {path}: {e.strerror}", EXIT_IO)


def live_log_coverage(path, stats, build):
    """Fraction of the exchanged samples lcm-logger caught (it is best effort): distinct
    sequence numbers, so re-published samples and the end-of-run marker do not count; None
    when there is no live log."""
    if not path.exists() or not stats.get("cycles"):
        return None
    import lcm
    sys.path.insert(0, str(Path(build) / "gen" / "lcm" / "py"))
    from adcs import sensor_sample_t
    seqs = set()
    for ev in lcm.EventLog(str(path), "r"):
        if ev.channel == "ADCS_SENSORS":
            try:
                m = sensor_sample_t.decode(ev.data)
            except ValueError:
                continue  # not the run's (counted by the plant)
            # the run's own samples only: the bus may carry another run's or forged ones
            if not m.flags & sensor_sample_t.FLAG_END and m.run_id == stats.get("run_id"):
                seqs.add(m.seq)
    return round(min(len(seqs), stats["cycles"]) / stats["cycles"], 4)


def attitude_target(stats):
    """-> (q_TO as (w, x, y, z) or None, label).  Wheel scenarios point at the firmware's
    slew target q_TO (slew.axis_*, slew.angle_deg) once SLEW/POINT is entered; magnetic ones
    at the orbital frame (the CSV's att_err_deg)."""
    import numpy as np
    tgt = stats.get("slew_target") or [None]
    wheel_modes = any(m["to"] in (3, 4) for m in stats.get("mode_transitions", []))
    if wheel_modes and None not in tgt and any(tgt[:3]):
        e = np.array(tgt[:3], dtype=float)
        e /= np.linalg.norm(e)
        half = math.radians(tgt[3]) / 2
        q_to = np.array([math.cos(half), *(math.sin(half) * e)])
        return q_to, (f"slew target: {tgt[3]:g} deg about "
                      f"({e[0]:.3f}, {e[1]:.3f}, {e[2]:.3f}) from the orbital frame")
    return None, "orbital frame"


def run_figures(stats):
    """The accumulator of the run's figures from sil.csv (sil_csv.Figures) for this run's
    detumble switch and attitude target."""
    from adcs_harness.run import sil_csv
    thr = math.degrees(stats.get("detumble_threshold_rad_s") or 0.0)
    dwell = float(stats.get("detumble_dwell_s") or 0.0)
    return sil_csv.Figures(thr, dwell, attitude_target(stats)[0])


def summarize(figs, stats, name, transport, wall_total_s, modes, stand_figs=None):
    """figs: run_figures(stats).result() (None without rows); modes: AdcsMode value -> name
    (tools/adcs_harness/run/adcs_io.py, from firmware/hal/adcs_io.h); stand_figs: a ground-stand run's figures
    (tools/adcs_harness/run/stand_run.py), which replace the orbital ones: a stand has no orbit."""
    s = {
        "scenario": name,
        "seed": stats.get("seed"),
        "transport": transport,
        "backend": stats.get("backend"),
        "status": "ok" if stats.get("status") == 0 else "failed",
        "error": stats.get("error") or None,
        "sim_time_s": stats.get("sim_time_s"),
        "wall_time_s": stats.get("wall_time_s"),
        "real_time_factor": stats.get("real_time_factor"),
        "wall_time_total_s": round(wall_total_s, 3),
        "cycles": stats.get("cycles"),
        "republish": stats.get("republish"),
        "run_id": stats.get("run_id"),
        "rejected_foreign": stats.get("rejected_foreign"),
        "rejected_undecodable": stats.get("rejected_undecodable"),
        "rejected_by_firmware": stats.get("rejected_by_firmware"),
        "max_abs_pwm": stats.get("max_abs_pwm"),
        "max_abs_voltage_V": stats.get("max_abs_voltage_V"),
        "mode_transitions": [
            {"t_s": m["t_s"], "from": modes.get(m["from"], m["from"]),
             "to": modes.get(m["to"], m["to"])} for m in stats.get("mode_transitions", [])],
        "n_mode_transitions": stats.get("n_mode_transitions"),
    }
    # environment torques, when the scenario switches them on (disturb.srp, disturb.aero)
    for k in ("max_abs_torque_srp_Nm", "max_abs_torque_aero_Nm", "min_lit_fraction"):
        if k in stats:
            s[k] = stats[k]
    if "stand" in stats:
        s["stand"] = stats["stand"]
        s.update(stand_figs or {"stand_phi_final_deg": None, "stand_settling_time_s": None})
        return s
    if figs is None:
        s.update(detumble_time_s=None, final_attitude_error_deg=None,
                 max_attitude_error_last_orbit_deg=None, final_rate_deg_s=None)
        return s
    # detumble: the first time |omega_rel| stays below the firmware's switch threshold for
    # its dwell time (mode.rate_low_deg_s, mode.dwell_s), when DETUMBLE's exit is first met
    s["detumble_time_s"] = figs["detumble_time_s"]
    s["detumble_threshold_deg_s"] = math.degrees(stats.get("detumble_threshold_rad_s") or 0.0)
    s["detumble_dwell_s"] = float(stats.get("detumble_dwell_s") or 0.0)
    s["orbit_period_s"] = figs["orbit_period_s"]
    s["orbits"] = figs["orbits"]
    s["attitude_target"] = attitude_target(stats)[1]
    for k in ("final_attitude_error_deg", "max_attitude_error_last_orbit_deg",
              "final_rate_deg_s", "initial_rate_deg_s"):
        s[k] = figs[k]
    return s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", nargs="?", default="default",
                    help="scenario name in sim/scenarios (default: default) or a .scn path")
    ap.add_argument("--build", default="build", help="build directory (default: build)")
    ap.add_argument("--out", help="output directory (default: out/<scenario>)")
    ap.add_argument("--seed", type=int, help="override the scenario's noise seed")
    ap.add_argument("--duration-s", type=float, help="override the scenario's run length")
    ap.add_argument("--csv-every", type=int, default=10,
                    help="CSV row every N firmware cycles (default 10 = 1 Hz)")
    ap.add_argument("--sim-log-every", type=int, default=1, metavar="N",
                    help="the lockstep exchange (sample, CAN frames, answer) of every N-th "
                         "cycle in sil_sim.lcmlog; telemetry, events and truth always "
                         "(default 1: every cycle; make sil uses 10)")
    ap.add_argument("--timeout-s", type=float, default=5.0,
                    help="fail when the firmware does not answer within S s (default 5)")
    ap.add_argument("--single-process", action="store_true",
                    help="plant and firmware in one process over memq:// (no live log)")
    ap.add_argument("--direct", action="store_true",
                    help="single process with no message bus between plant and firmware "
                         "(adcs_sil1 --transport direct: the same bytes as memq, ~1.9x as "
                         "fast; not with --can)")
    ap.add_argument("--no-helpers", action="store_true",
                    help="single process: no helper processes on the second core (orbit/field "
                         "knots ahead, file writer); for many runs in parallel, same outputs")
    ap.add_argument("--no-sim-log", action="store_true",
                    help="no sil_sim.lcmlog (long runs, Monte Carlo runs: the CSV and "
                         "summary.json are all they read)")
    ap.add_argument("--can", action="store_true",
                    help="the firmware commands coils and wheels only through CAN frames "
                         "(channel CAN_TCU) to the torquer control unit model in the plant")
    ap.add_argument("--truth-attitude", action="store_true",
                    help="controller-only run: the firmware gets the plant's true attitude "
                         "(ADCS_IN_ATT_EXT) instead of its estimate")
    ap.add_argument("--command-mode", action="append", default=[], metavar="T:MODE",
                    help="single process: ground-command firmware mode MODE (0..4 or SAFE, "
                         "DETUMBLE, STABILIZE, SLEW, POINT) at the first cycle at or after T s, "
                         "once more on the next cycle if refused (repeatable)")
    ap.add_argument("--slew-plan", action="store_true",
                    help="single process: write the slew plan the firmware made on entering "
                         "SLEW to <out>/slew_plan.json")
    ap.add_argument("--fw-stats", action="store_true",
                    help="single process: write the firmware's accounting of the run to "
                         "<out>/fw_stats.json")
    ap.add_argument("--through-end", action="store_true",
                    help="single process: also fly and record the cycle at t = duration (a run "
                         "of D s otherwise ends with the cycle at D minus one cycle)")
    ap.add_argument("--host-net", action="store_true",
                    help="use the host network (lcm-spy can watch) instead of a namespace")
    ap.add_argument("--live-log", action="store_true",
                    help="two processes: also capture the live bus with lcm-logger into "
                         "sil_live.lcmlog (off by default: it duplicates the sim log, about "
                         "400 MB on a default run, and it is best effort)")
    ap.add_argument("--no-live-log", action="store_true",
                    help="the default (kept for old command lines): no lcm-logger")
    ap.add_argument("--run-id", type=int, metavar="N",
                    help="the run identifier carried and checked in every lockstep message "
                         "(default: random per two-process run, 0 in one process)")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    ap.add_argument("--standin", action="store_true",
                    help="TEST ONLY: use the stand-in plant/firmware of tests/e2e")
    ap.add_argument("--standin-fw", action="store_true",
                    help="TEST ONLY: the real plant with the stand-in firmware of tests/e2e")
    ap.add_argument("--fw-arg", action="append", default=[],
                    help="extra option for adcs_fw (repeatable), e.g. --fw-arg=--drop-every=7")
    ap.add_argument("--pil", action="store_true",
                    help="fly the flight image (QEMU netduinoplus2, build/arm-m4f/" + PIL_ELF_NAME +
                         ") closed loop instead of the host build: single process, outputs in "
                         "out/pil-<scenario>/, plus pil_stats.csv and qemu.log")
    ap.add_argument("--pil-reset-at-s", type=float, metavar="T",
                    help="with --pil: kill and restart the emulator once at simulated time T "
                         "(a board reset in mid-run)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    args = ap.parse_args(argv)
    Stop.install()
    try:
        return run(args, argv)
    except SilError as e:
        log(str(e))
        return e.status
    except OSError as e:  # anything the paths below did not name themselves
        log(f"error: {e.strerror or e} ({e.filename or 'no file'})")
        return EXIT_IO
    except Exception as e:  # never a traceback: one line naming the cause
        log(f"internal error: {type(e).__name__}: {e}")
        return 1


def transport_name(args):
    t = "pil-netduinoplus2" if args.pil else "direct" if args.direct else "memq" if args.single_process else (
        "udpm-host-net" if args.host_net else "udpm-netns")
    if args.can:
        t += "+can"
    if args.truth_attitude:
        t += "+truth-attitude"
    return t


class OutLock:
    """<out>.lock with the runner's pid, created exclusively; a lock whose pid is no longer
    running is stale and taken over."""

    def __init__(self, out):
        self.path = out.parent / (out.name + ".lock")
        self.held = False

    def acquire(self):
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
            except FileExistsError:
                pid = self.holder()
                if pid is not None and pid_alive(pid):
                    raise SilError(f"output directory {self.path.with_suffix('')} is in use by "
                                   f"run pid {pid} (lock file {self.path}); wait for it or "
                                   f"give another --out", EXIT_BUSY)
                log(f"removing stale lock {self.path} (pid {pid} is not running)")
                self.path.unlink(missing_ok=True)
                continue
            except OSError as e:
                raise SilError(f"cannot create the lock file {self.path}: {e.strerror}", EXIT_IO)
            with os.fdopen(fd, "w") as f:
                f.write(f"{os.getpid()}\n")
            self.held = True
            return
        raise SilError(f"cannot take the lock {self.path} (another run keeps taking it)", EXIT_BUSY)

    def holder(self):
        try:
            return int(self.path.read_text().split()[0])
        except (OSError, ValueError, IndexError):
            return None

    def release(self):
        if self.held and self.holder() == os.getpid():
            self.path.unlink(missing_ok=True)
        self.held = False


def pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    st = Path(f"/proc/{pid}/stat")
    try:  # a zombie holds no lock
        text = st.read_text()
        return text[text.rindex(")") + 2] != "Z"
    except (OSError, ValueError, IndexError):
        return True


OUTPUT_FILES = ("summary.json", "run_stats.json", "sil.csv", "sil_sim.lcmlog", "sil_live.lcmlog",
                "slew_plan.json", "fw_stats.json", "pil_stats.csv", "pil_link.json", "qemu.log",
                "attitude_vs_u.png", "wheels.png", "modes.png", "actuators.png")


def publish(work, out):
    """The run's files from work into out: each replaces the previous run's file of that name
    (a rename on the same file system), a previous output this run did not make is removed,
    other files stay; summary.json moves last."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise SilError(f"cannot create the output directory {out}: {e.strerror}", EXIT_IO)
    made = {f.name for f in work.iterdir()}
    for stale in OUTPUT_FILES:
        if stale not in made:
            (out / stale).unlink(missing_ok=True)
    for f in sorted(work.iterdir(), key=lambda f: f.name == "summary.json"):
        os.replace(f, out / f.name)
    work.rmdir()


def out_dir(args, name):
    return (Path(args.out) if args.out else
            ROOT / "out" / (f"pil-{name}" if args.pil else name)).absolute()


def run(args, argv):
    """A refusal before the run (exit 2) writes its summary beside --out, never into it."""
    try:
        return run_checked(args, argv)
    except SilError as e:
        if e.status == 2:
            write_rejected(out_dir(args, Path(args.scenario).stem), args, e)
        raise


def write_rejected(out, args, e):
    """<out>.rejected.json: status "rejected" and the error (only if out's parent exists)."""
    if not out.parent.is_dir():
        return
    try:
        write_json(out.parent / (out.name + ".rejected.json"),
                   {"scenario": args.scenario, "status": "rejected", "error": str(e),
                    "out": str(out)})
    except SilError:
        pass


def run_checked(args, argv):
    if args.csv_every < 1:
        raise SilError("--csv-every must be >= 1", 2)
    if args.sim_log_every < 1:
        raise SilError("--sim-log-every must be >= 1", 2)
    if args.direct and (not args.single_process or args.can or args.pil):
        raise SilError("--direct needs --single-process and no --can / --pil", 2)
    name, scn = resolve_scenario(args.scenario)
    if args.pil_reset_at_s is not None and not args.pil:
        raise SilError("--pil-reset-at-s needs --pil", 2)
    if args.pil:
        if args.standin or args.standin_fw or args.host_net:
            raise SilError("--pil runs the flight image in one process: no --standin, "
                           "--standin-fw or --host-net", 2)
        if args.command_mode or args.slew_plan or args.fw_stats:
            raise SilError("--command-mode, --slew-plan and --fw-stats command the host "
                           "build's firmware in memory; not with --pil", 2)
        args.single_process = True
    if args.standin_fw and args.single_process:
        raise SilError("--standin-fw works with two processes only", 2)
    if (args.command_mode or args.slew_plan or args.fw_stats or args.through_end) \
            and not args.single_process:
        raise SilError("--command-mode, --slew-plan, --fw-stats and --through-end need "
                       "--single-process "
                       "(the firmware app runs inside the runner)", 2)
    if args.live_log and args.single_process:
        raise SilError("--live-log needs two processes (there is no bus to capture over memq)", 2)
    bins = binaries(args.build, args.standin, args.standin_fw, args.single_process, args.pil)
    try:
        io = adcs_io.load(args.build)
    except adcs_io.IoContractError as e:
        raise SilError(str(e), 2)
    out = out_dir(args, name)
    rejected = out.parent / (out.name + ".rejected.json")
    need_ns = not args.single_process and not args.host_net and os.environ.get(NETNS_ENV) != "1"
    if need_ns:
        if shutil.which("unshare") is None or shutil.which("ip") is None:
            raise SilError("unshare/ip not found (util-linux, iproute2); use --host-net or "
                           "--single-process")
        env = dict(os.environ, **{NETNS_ENV: "1"})
        cmd = in_namespace_cmd([sys.executable, str(Path(__file__).resolve()),
                                *(argv if argv is not None else sys.argv[1:])])
        inner = subprocess.Popen(cmd, env=env, process_group=0)
        try:
            Stop.set_target(inner)
            rc = inner.wait()
        finally:
            Stop.set_target(None)
            stop_proc(inner, signal.SIGTERM, wait_s=30.0)
        if rc == 1 and not out.exists() and not rejected.exists():
            log("could not enter a private network namespace (unshare -n needs root or "
                "user namespaces); use --host-net or --single-process")
        if Stop.sig and rc == 0:
            rc = Stop.status()
        return rc

    transport = transport_name(args)
    # Validation before anything in --out is touched: a refused scenario leaves the previous
    # run's outputs as they were; its summary goes beside --out.
    check_scenario(args, bins, scn, ground_args(args, out))
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise SilError(f"cannot create the output directory {out}: {e.strerror}", EXIT_IO)
    if out.exists() and not out.is_dir():
        raise SilError(f"cannot create the output directory {out}: it exists and is not a "
                       "directory", EXIT_IO)
    lock = OutLock(out)
    lock.acquire()
    work = out.parent / f"{out.name}.partial-{os.getpid()}"
    try:
        try:
            work.mkdir()
        except OSError as e:
            raise SilError(f"cannot create the output directory {work}: {e.strerror}", EXIT_IO)
        rejected.unlink(missing_ok=True)
        return run_into(args, name, scn, bins, io, out, work, transport)
    finally:
        shutil.rmtree(work, ignore_errors=True)
        lock.release()


def run_into(args, name, scn, bins, io, out, work, transport):
    """The run with its outputs in work, then published into out (also when it failed or was
    interrupted: what was logged is kept, summary.json says what happened)."""
    log(f"scenario {name} ({scn}), transport {transport}, outputs in {out}")
    if args.host_net and not args.single_process:
        jar = Path(args.build) / "gen" / "lcm-java" / "adcs_lcmtypes.jar"
        log(f"watch live: CLASSPATH={jar} {Path(sys.executable).parent / 'lcm-spy'}"
            + ("" if jar.exists() else f"  (build the jar: make BUILD={args.build} _sil-java)"))
    fail = None
    reserve_json(work / "summary.json", {"scenario": name, "transport": transport,
                                         "status": "failed",
                                         "error": "the runner ended before the run did"})
    try:
        plant_rc, fw_rc, wall = run_processes(args, name, scn, work, bins)
    except SilError as e:
        fail, plant_rc, fw_rc, wall = e, None, None, 0.0

    stats, notes = {}, []
    stats_path = work / "run_stats.json"
    if stats_path.exists():
        try:
            stats, fixed = read_json_lenient(stats_path)
            if fixed:  # valid JSON on disk too
                write_json(stats_path, stats)
        except SilError as e:
            if plant_rc == 0 and fail is None:
                fail = e
            notes.append(str(e))
            stats = {}
    try:
        vfs = os.statvfs(work)
        if vfs.f_bavail == 0:
            notes.append(f"no space left on the file system of {out} (disk full)")
    except OSError:
        pass
    if stats:
        thr = fw_param(bins, scn, "mode.rate_low_deg_s")
        if thr is not None:
            stats["detumble_threshold_rad_s"] = math.radians(thr)
        stats["detumble_dwell_s"] = fw_param(bins, scn, "mode.dwell_s") or 0.0
        stats["slew_target"] = [fw_param(bins, scn, f"slew.{k}")
                                for k in ("axis_x", "axis_y", "axis_z", "angle_deg")]
    figures = run_figures(stats or {})
    want_plots = not args.no_plots
    stand_acc = None
    if stats and "stand" in stats:
        from adcs_harness.run import stand_run
        stand_acc = stand_run.Series(stats["stand"])
    csv, csv_note = (read_run_csv(work / "sil.csv", figures, want_plots, stand_acc)
                     if (work / "sil.csv").exists() else (None, None))
    stand_ser = stand_acc.result() if stand_acc is not None else None

    interrupted = bool(Stop.sig) and (fail is None or fail.status == Stop.status()) and \
        plant_rc in (None, 5, 128 + Stop.sig, -Stop.sig)
    who = "adcs_sil1" if args.single_process else "plant"
    if interrupted:
        status, code = "interrupted", Stop.status()
        error = (stats.get("error") or (str(fail) if fail else None)
                 or f"interrupted by {signal.Signals(Stop.sig).name}")
    elif fail is not None:
        status, code, error = "failed", fail.status, str(fail)
    elif plant_rc != 0 or (not args.single_process and fw_rc not in (0, None)):
        status = "failed"
        msgs = [describe_rc(who, plant_rc)]
        if not args.single_process:
            msgs.append(describe_rc("firmware", fw_rc))
        if stats.get("error"):
            msgs.append(stats["error"])
        msgs += notes
        if csv_note:
            msgs.append(csv_note)
        killed = (isinstance(plant_rc, int) and plant_rc < 0) or \
            (isinstance(fw_rc, int) and fw_rc < 0)
        code = (EXIT_KILLED if killed else 3 if fw_rc in ("stopped", "hung") else
                plant_rc if isinstance(plant_rc, int) and 0 < plant_rc < 128 else 1)
        error = "run FAILED: " + "; ".join(msgs)
    else:
        status, code, error = "ok", 0, None
        if csv_note:  # a complete run with a damaged CSV is not ok
            status, code, error = "failed", EXIT_IO, csv_note

    if stats:
        summary = summarize(figures.result(), stats, name, transport, wall, io.modes,
                            stand_run.figures(stand_ser, stats["stand"])
                            if stand_ser is not None else None)
        summary["live_log_coverage"] = live_log_coverage(work / "sil_live.lcmlog", stats,
                                                         args.build)
        if args.pil:
            summary["target"] = pil_target_stats(work / "pil_stats.csv")
    else:
        # No run_stats.json (the plant was killed): the time reached is the CSV's last row.
        summary = {"scenario": name, "seed": None, "transport": transport,
                   "sim_time_s": figures.t_last,
                   "wall_time_total_s": round(wall, 3)}
    summary["status"] = status
    summary["error"] = error
    if csv_note:
        summary["csv_note"] = csv_note
    plot_error = None
    if status == "ok" and not args.no_plots and csv is not None:
        try:
            from adcs_harness.run import plot_sil
            plot_sil.plot_all(csv, work, name, io.mode_names, stand=stand_ser is not None)
            if stand_ser is not None:
                stand_run.plot(stand_ser, stats["stand"], work, name)
        except Exception as e:  # the run's data is fine; say what failed
            plot_error = f"plotting failed ({type(e).__name__}: {e})"
            summary["plot_error"] = plot_error
    written = write_json(work / "summary.json", summary)
    try:
        publish(work, out)
    except OSError as e:
        raise SilError(f"cannot move the outputs into {out}: {e.strerror}; they are in {work}",
                       EXIT_IO)
    if status == "interrupted":
        t = written.get("sim_time_s")
        raise SilError(f"interrupted by {signal.Signals(Stop.sig).name} at t = "
                       f"{t if t is not None else 0:.1f} s simulated; the outputs in {out} are "
                       f"complete up to the last whole cycle (summary.json status "
                       f"\"interrupted\")", code)
    if status != "ok":
        raise SilError(f"{error}. Kept what was logged in {out}", code)
    if plot_error:
        raise SilError(f"{plot_error}; the logs, CSV and summary.json in {out} are complete",
                       EXIT_IO)
    s = written
    fmt = (lambda v, spec: "n/a" if v is None else format(v, spec))
    if "stand" in s:
        settle = s.get("stand_settling_time_s")
        log(f"done: {fmt(s['sim_time_s'], '.0f')} s simulated at "
            f"{fmt(s['real_time_factor'], '.0f')}x real time; stand: phi "
            f"{fmt(s.get('stand_phi0_deg'), '.3g')} -> {fmt(s.get('stand_phi_final_deg'), '.3g')}"
            f" deg, " + (f"within {fmt(s.get('stand_band_deg'), 'g')} deg from "
                         f"t = {settle:.0f} s" if settle is not None else
                         f"not settled within {fmt(s.get('stand_band_deg'), 'g')} deg (largest "
                         f"|phi| in the last quarter "
                         f"{fmt(s.get('stand_max_abs_phi_last_quarter_deg'), '.3g')} deg)") +
            f", peak dipole {fmt(s.get('stand_peak_dipole_Am2'), '.3g')} A m^2")
    else:
        log(f"done: {fmt(s['sim_time_s'], '.0f')} s simulated at "
            f"{fmt(s['real_time_factor'], '.0f')}x real time; "
            f"detumble {s['detumble_time_s']} s, final attitude error "
            f"{fmt(s['final_attitude_error_deg'], '.3g')} deg, final rate "
            f"{fmt(s['final_rate_deg_s'], '.3g')} deg/s")
    print(f"SIL outputs: {out}  (summary.json, sil.csv"
          f"{', sil_sim.lcmlog' if not args.no_sim_log else ''}"
          f"{', sil_live.lcmlog' if args.live_log else ''}"
          f"{', *.png' if not args.no_plots else ''})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
