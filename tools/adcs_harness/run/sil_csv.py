"""sil.csv read in bounded memory: whole rows only, in chunks, the run's figures computed on
the way and the plots' data reduced to an envelope of at most a fixed number of points.

A 50-orbit run's CSV is 226 MB (287,000 rows of 67 numbers): read whole, the runner's peak
RSS was 520 MB and grew with the run.  Here it holds one chunk, the reduced plot data and
two columns of the rows that may still fall in the last orbit.
"""
import math

import numpy as np

CHUNK_ROWS = 20000
PLOT_POINTS = 20000  # per curve: more than a figure has pixels across, so no detail is lost
# Columns sampled at the bin's first and last row, not enveloped: time, and the argument of
# latitude (unwrapped by the plots: a bin's min and max would straddle its 2 pi wrap).
_SAMPLED = ("t_s", "u_rad")


def scan(path):
    """-> (header, n_rows, note): the column names, the number of whole rows (ended by a
    newline), and a note when the last row is cut short (None otherwise).  header is None
    for an empty file."""
    with open(path, "rb") as f:
        header = f.readline().decode("utf-8", errors="replace").strip().split(",")
        n_lines = 0
        for chunk in iter(lambda: f.read(1 << 20), b""):
            n_lines += chunk.count(b"\n")
        size = f.tell()
        f.seek(max(0, size - 65536))
        tail = f.read()
    if header == [""]:
        return None, 0, ("sil.csv is empty" if size == 0 else None)
    cut = tail.rsplit(b"\n", 1)[-1] if size and not tail.endswith(b"\n") else b""
    note = None
    if cut:
        note = (f"sil.csv is truncated: its last row has {cut.count(b',') + 1} of "
                f"{len(header)} fields and no line end (the process writing it stopped "
                f"mid-row); the summary uses the {n_lines} whole rows")
    return header, n_lines, note


class DamagedCsv(ValueError):
    pass


def chunks(path, header, n_rows, rows=CHUNK_ROWS):
    """The n_rows whole rows as {column: float array} chunks of at most `rows` rows.
    Raises DamagedCsv for a row that does not parse or has the wrong number of fields."""
    with open(path, "rb") as f:
        f.readline()
        left = n_rows
        while left > 0:
            lines = []
            for _ in range(min(rows, left)):
                lines.append(f.readline().decode("utf-8", errors="replace"))
            left -= len(lines)
            try:
                data = np.loadtxt(lines, delimiter=",", ndmin=2)
            except ValueError as e:
                raise DamagedCsv(f"sil.csv has a damaged row ({e})") from None
            if data.shape[1] != len(header):
                raise DamagedCsv(f"sil.csv rows have {data.shape[1]} fields, its header "
                                 f"{len(header)}")
            yield {h: data[:, i] for i, h in enumerate(header)}


class Envelope:
    """Per column, the min and max of each bin of k rows (two points per bin, so a peak
    survives); t_s and u_rad at the bin's first and last row.  k = 1 (every row kept as
    is) when the run has at most `points` rows."""

    def __init__(self, n_rows, points=PLOT_POINTS):
        self.k = 1 if n_rows <= points else math.ceil(n_rows / (points // 2))
        self.parts = {}
        self.carry = None  # rows of a bin not yet complete

    def _emit(self, block):
        n = len(next(iter(block.values())))
        if self.k == 1:
            for h, v in block.items():
                self.parts.setdefault(h, []).append(v)
            return
        nb = n // self.k
        for h, v in block.items():
            b = v[:nb * self.k].reshape(nb, self.k)
            if h in _SAMPLED:
                two = np.stack([b[:, 0], b[:, -1]], axis=1)
            else:
                two = np.stack([b.min(axis=1), b.max(axis=1)], axis=1)
            self.parts.setdefault(h, []).append(two.reshape(-1))

    def feed(self, chunk):
        if self.carry is not None:
            chunk = {h: np.concatenate([self.carry[h], v]) for h, v in chunk.items()}
        n = len(next(iter(chunk.values())))
        whole = n - n % self.k
        self._emit({h: v[:whole] for h, v in chunk.items()})
        self.carry = {h: v[whole:] for h, v in chunk.items()} if whole < n else None

    def result(self):
        if self.carry is not None:  # the last, short bin: its rows as they are
            for h, v in self.carry.items():
                self.parts.setdefault(h, []).append(v)
            self.carry = None
        return {h: np.concatenate(v) for h, v in self.parts.items()} if self.parts else None


class Figures:
    """The summary's figures from the rows, fed in order (the same numbers as computing them
    on the whole columns at once).

    thr_deg_s, dwell_s: the firmware's DETUMBLE exit (mode.rate_low_deg_s, mode.dwell_s);
    q_target: the attitude target as a quaternion (w, x, y, z) relative to the orbital
    frame, or None to use the CSV's att_err_deg (the orbital frame)."""

    def __init__(self, thr_deg_s, dwell_s, q_target=None):
        self.thr, self.dwell, self.q_target = thr_deg_s, dwell_s, q_target
        self.n = 0
        self.detumble_t = None
        self.run_start = None      # t of the first row of the current run below thr
        self.u0 = self.u_last_raw = None
        self.u_corr = 0.0          # the unwrap's correction so far (np.unwrap's cumsum)
        self.t0 = self.t_last = None
        self.att_last = self.rate_last = self.rate0 = None
        self.ts, self.atts = [], []  # (t, att) per chunk, for the max over the last orbit

    def _detumble(self, t, rate):
        if self.detumble_t is not None or self.thr <= 0:
            return
        below = rate < self.thr
        for i in range(len(t)):
            if below[i]:
                if self.run_start is None:
                    self.run_start = t[i]
                    # the rest of the chunk is scanned row by row only while below
            else:
                if self.run_start is not None and t[i] - self.run_start >= self.dwell:
                    self.detumble_t = float(self.run_start)
                    return
                self.run_start = None

    def _unwrap(self, u):
        """u unwrapped as np.unwrap on the whole column would: the corrections summed in
        the same order (the running total first)."""
        p = u if self.u_last_raw is None else np.concatenate([[self.u_last_raw], u])
        dd = np.diff(p)
        ddmod = np.mod(dd + math.pi, 2 * math.pi) - math.pi
        ddmod[(ddmod == -math.pi) & (dd > 0)] = math.pi
        corr = ddmod - dd
        corr[np.abs(dd) < math.pi] = 0
        total = np.cumsum(np.concatenate([[self.u_corr], corr]))
        self.u_corr = float(total[-1])
        self.u_last_raw = float(u[-1])
        return self.u_last_raw + self.u_corr

    def feed(self, c):
        t = c["t_s"]
        if len(t) == 0:
            return
        rate = c["rate_BO_deg_s"]
        if self.n == 0:
            self.t0, self.rate0, self.u0 = float(t[0]), float(rate[0]), float(c["u_rad"][0])
        self._detumble(t, rate)
        self.u_end = self._unwrap(c["u_rad"])
        if self.q_target is None:
            att = c["att_err_deg"]
        else:
            q_bo = np.stack([c[f"q_BO_{k}"] for k in "wxyz"], axis=1)
            dot = np.clip(np.abs(q_bo @ self.q_target), 0.0, 1.0)
            att = np.degrees(2 * np.arccos(dot))
        self.ts.append(t.copy())
        self.atts.append(np.asarray(att, dtype=float).copy())
        self.n += len(t)
        self.t_last, self.att_last, self.rate_last = float(t[-1]), float(att[-1]), float(rate[-1])
        # keep (t, att) only for rows that may still be in the last orbit: a run's orbit is
        # at least its period so far, and its period is over 84 min (below 6,371 km no orbit)
        horizon = self.t_last - 2.0 * self._period_guess()
        while len(self.ts) > 1 and self.ts[0][-1] < horizon:
            self.ts.pop(0)
            self.atts.pop(0)

    def _period_guess(self):
        du = self.u_end - self.u0
        if self.n > 2 and du != 0 and self.t_last > self.t0:
            return abs(2 * math.pi * (self.t_last - self.t0) / du)
        return math.inf

    def result(self):
        """-> dict of the figures, or None for no rows."""
        if self.n == 0:
            return None
        r = {"detumble_time_s": self.detumble_t}
        if self.detumble_t is None and self.run_start is not None and self.thr > 0 and \
                self.t_last - self.run_start >= self.dwell:
            r["detumble_time_s"] = float(self.run_start)
        period = None
        if self.n > 2 and self.u_end != self.u0:
            period = 2 * math.pi * (self.t_last - self.t0) / (self.u_end - self.u0)
        r["orbit_period_s"] = period
        r["orbits"] = (self.t_last - self.t0) / period if period else None
        r["final_attitude_error_deg"] = self.att_last
        t = np.concatenate(self.ts)
        att = np.concatenate(self.atts)
        last = t >= (self.t_last - period) if period else np.ones_like(t, dtype=bool)
        r["max_attitude_error_last_orbit_deg"] = float(att[last].max())
        r["final_rate_deg_s"] = self.rate_last
        r["initial_rate_deg_s"] = self.rate0
        return r
