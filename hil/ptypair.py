#!/usr/bin/env python3
"""A null-modem pair of pseudo-terminals: bytes written to one end come out of the other.

Lets two programs that each expect a serial port (the C firmware's SLCAN backend and
python-can's `slcan` interface) talk over SLCAN without an adapter, like
`socat pty,raw pty,raw`.  CLI: prints the two device paths, relays until interrupted.
"""
from __future__ import annotations

import argparse
import os
import select
import sys
import threading
import tty


class PtyPair:
    def __init__(self):
        self._m = []
        self.paths = []
        self._slaves = []
        for _ in range(2):
            m, s = os.openpty()
            tty.setraw(s)  # no echo, no CR/NL translation: SLCAN uses bare '\r'
            self._m.append(m)
            self._slaves.append(s)  # kept open so neither side sees a hang-up
            self.paths.append(os.ttyname(s))
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self.bytes = [0, 0]

    def _run(self):
        a, b = self._m
        while not self._stop.is_set():
            r, _, _ = select.select([a, b], [], [], 0.05)
            for fd in r:
                try:
                    data = os.read(fd, 4096)
                except OSError:
                    continue
                if data:
                    dst = b if fd == a else a
                    self.bytes[0 if fd == a else 1] += len(data)
                    view = memoryview(data)
                    while view:
                        try:
                            view = view[os.write(dst, view):]
                        except BlockingIOError:
                            select.select([], [dst], [], 0.05)

    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        self._thread.join(timeout=2)
        for fd in self._m + self._slaves:
            try:
                os.close(fd)
            except OSError:
                pass

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.parse_args(argv)
    with PtyPair() as p:
        print(p.paths[0], p.paths[1], flush=True)
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
