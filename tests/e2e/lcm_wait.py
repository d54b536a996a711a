#!/usr/bin/env python3
"""Bounded waits on an lcm-logger file, so multi-process tests wait for a condition instead
of sleeping a guessed time.

  lcm_wait.py ready LOG            publish on ADCS_TEST_PROBE until LOG holds a probe event
                                   (the logger is subscribed and writing)
  lcm_wait.py count LOG CHANNEL N  wait until LOG holds N events on CHANNEL [--sender S:
                                   only adcs_can_frame_t frames from sender S]

Exit 0 when the condition holds, 1 (with the count reached) when the bound ran out.  The
logger must subscribe to ADCS_TEST_PROBE for `ready` (it is in lcm-logger's default '.*').
"""
import argparse
import sys
import time
from pathlib import Path

import lcm

PROBE = "ADCS_TEST_PROBE"


def can_frame_t():
    """The generated CAN frame type (hil/lcm_can.py caches it; the path is added once)."""
    root = str(Path(__file__).resolve().parents[2])
    if root not in sys.path:
        sys.path.insert(0, root)
    from hil import lcm_can
    return lcm_can.can_frame_t()


def events(path, channel, sender=None):
    """Events on channel in the log so far (a partly written last event is not counted)."""
    n = 0
    try:
        log = lcm.EventLog(str(path), "r")
    except (OSError, ValueError):
        return 0
    cls = can_frame_t() if sender is not None else None
    try:
        for ev in log:
            if ev.channel == channel and (cls is None or cls.decode(ev.data).sender == sender):
                n += 1
    except (OSError, ValueError, IOError):
        pass
    finally:
        log.close()
    return n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("ready", "count"))
    ap.add_argument("log", type=Path)
    ap.add_argument("channel", nargs="?")
    ap.add_argument("n", nargs="?", type=int)
    ap.add_argument("--sender", type=int, help="count only CAN frames of this sender")
    ap.add_argument("--timeout-s", type=float, default=30.0, help="the bound (default 30 s)")
    args = ap.parse_args(argv)
    deadline = time.monotonic() + args.timeout_s
    if args.what == "ready":
        lc = lcm.LCM()
        while time.monotonic() < deadline:
            lc.publish(PROBE, b"probe")
            time.sleep(0.05)
            if events(args.log, PROBE) > 0:
                return 0
        print(f"lcm_wait: {args.log} recorded no probe in {args.timeout_s} s", file=sys.stderr)
        return 1
    if args.channel is None or args.n is None:
        ap.error("count needs CHANNEL and N")
    n = 0
    while time.monotonic() < deadline:
        n = events(args.log, args.channel, args.sender)
        if n >= args.n:
            return 0
        time.sleep(0.05)
    print(f"lcm_wait: {args.log} has {n} of {args.n} events on {args.channel}", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
