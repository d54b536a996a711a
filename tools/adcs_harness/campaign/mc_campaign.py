"""Monte Carlo campaign files (sim/campaigns/*.mc): parse, validate, draw the runs.

The format is the scenario format's (`key = value unit`, one setting a line, `#` comments,
every error naming file, line and key).  Grammar:

    line        := key '=' value [unit] [# comment]
    campaign.scenario = PATH            base scenario, relative to the campaign file
    campaign.runs     = N -             number of runs (tools/adcs_harness/campaign/mc.py --runs overrides)
    campaign.seed     = N -             master seed
    campaign.batch    = N -             runs per Dask task (optional; default: automatic)
    campaign.timeout  = T s|min|h       wall-clock limit of one run (optional; default 600 s)
    campaign.figures  = NAME ... -      summary.json figures the report tabulates and plots
                                        (optional; default: detumble time, final and last-
                                        orbit attitude error, final rate)
    <scenario key> | fw.<param> = DIST unit      a dispersion, drawn per run
    <scenario key> | fw.<param> = TEXT [unit]    a constant override (verbatim)
    fault.<s>.<n>.probability = P -     the fault.<s>.<n>.* lines of this file apply to a
                                        run with probability P (one draw per run)
    require.<name> = EXPR               a requirement over summary.json keys
    require.<name>.probability = P -    the probability the requirement must hold with

    DIST := normal(V, V [, V, V])       mean, sigma [, lo, hi truncation bounds]
          | uniform(V, V)               lo, hi
          | choice(V, V, ...)           one of the alternatives, equally likely
          | attitude()                  a quaternion uniform on SO(3) (init.q_BO)
          | direction(DIST)             a direction uniform on the sphere times a magnitude
                                        drawn from the scalar DIST (init.omega_BN ...)
    V    := NUMBER+                     a scalar, or a vector: one independent draw per
                                        element (scalars broadcast over the longest V)
    a trailing `, common` in normal/uniform draws one variate for all elements (a vector
    dispersion: all axes scaled together) instead of one per element.

    EXPR := or;  or := and ('or' and)*;  and := not ('and' not)*;  not := 'not' not | cmp
    cmp  := sum [('<' | '<=' | '>' | '>=' | '==' | '!=') sum]
    sum  := prod (('+' | '-') prod)*;  prod := unary (('*' | '/') unary)*
    unary := '-' unary | NUMBER [UNIT] | NAME | 'abs' '(' sum ')' | '(' or ')'
    UNIT := s | min | h | orbit (the run's orbit period) | deg | rad | deg/s | rad/s | -

Dispersed keys and their units are validated by the firmware and plant themselves: a probe
scenario holding every setting of the campaign goes through `adcs_sil1 --check`, and its
error is reported at the campaign line that produced it.

Seeds: run i's SeedSequence is SeedSequence(master seed, spawn_key=(i,)) (what
SeedSequence(master).spawn(n)[i] is); its two children seed the dispersion draws (numpy
PCG64, the file's lines in order) and give the plant's noise seed (run.seed, 32 bits), so each
run depends on (master seed, i) only: not on the number of runs, workers or finishing order.
"""
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]


class CampaignError(Exception):
    """One line: FILE:LINE: KEY: what is wrong."""


# ---------------------------------------------------------------------------------------
# Distributions
@dataclass
class Dist:
    kind: str                 # normal, uniform, choice, attitude, direction
    args: list = field(default_factory=list)   # vectors (lists of floats)
    common: bool = False
    inner: "Dist" = None      # direction's magnitude

    def size(self):
        if self.kind == "attitude":
            return 4
        if self.kind == "direction":
            return 3
        return max(len(a) for a in self.args)

    def draw(self, rng):
        """-> list of floats (the key's elements)."""
        n = self.size()
        if self.kind == "attitude":
            # Shoemake's uniform quaternion (w, x, y, z)
            u1, u2, u3 = rng.random(3)
            a, b = math.sqrt(1 - u1), math.sqrt(u1)
            q = [b * math.cos(2 * math.pi * u3), a * math.sin(2 * math.pi * u2),
                 a * math.cos(2 * math.pi * u2), b * math.sin(2 * math.pi * u3)]
            return q if q[0] >= 0 else [-v for v in q]
        if self.kind == "direction":
            v = rng.standard_normal(3)
            v /= np.linalg.norm(v)
            m = self.inner.draw(rng)[0]
            return [float(m * x) for x in v]
        if self.kind == "choice":
            alt = self.args[int(rng.integers(len(self.args)))]
            return list(alt)
        a = [np.broadcast_to(np.asarray(x, float), (n,)) for x in self.args]
        if self.kind == "uniform":
            u = np.full(n, rng.random()) if self.common else rng.random(n)
            return [float(x) for x in a[0] + u * (a[1] - a[0])]
        # normal, optionally truncated to [lo, hi] by inverse CDF (one variate per element
        # whatever the bounds, so the draws of later keys do not depend on them)
        from scipy.stats import norm
        u = np.full(n, rng.random()) if self.common else rng.random(n)
        if len(a) == 4:
            lo, hi = norm.cdf((a[2] - a[0]) / a[1]), norm.cdf((a[3] - a[0]) / a[1])
            u = lo + u * (hi - lo)
        return [float(x) for x in a[0] + a[1] * norm.ppf(u)]


_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_VEC = re.compile(rf"^\s*({_NUM})(\s+{_NUM})*\s*$")


def _vector(text, what):
    if not _VEC.match(text):
        raise ValueError(f"{what}: '{text.strip()}' is not a number or a vector of numbers")
    return [float(x) for x in text.split()]


def _split_args(s):
    """Top-level comma split (direction(uniform(0, 3)) nests)."""
    out, depth, cur = [], 0, ""
    for ch in s:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    out.append(cur)
    return [x.strip() for x in out]


_CALL = re.compile(r"^([a-z_]+)\s*\((.*)\)$", re.S)
DIST_NAMES = ("normal", "uniform", "choice", "attitude", "direction")


def parse_dist(text):
    """'normal(20, 2)' -> Dist; ValueError with the reason."""
    m = _CALL.match(text.strip())
    if not m:
        raise ValueError(f"'{text}' is not a distribution")
    name, inner = m.group(1), m.group(2).strip()
    if name not in DIST_NAMES:
        raise ValueError(f"unknown distribution '{name}' (known: {', '.join(DIST_NAMES)})")
    args = _split_args(inner) if inner else []
    if name == "attitude":
        if args:
            raise ValueError("attitude() takes no arguments")
        return Dist("attitude")
    if name == "direction":
        if len(args) != 1:
            raise ValueError("direction(DIST) takes one magnitude distribution")
        d = parse_dist(args[0])
        if d.kind in ("attitude", "direction") or d.size() != 1:
            raise ValueError("direction(): the magnitude must be a scalar distribution")
        return Dist("direction", inner=d)
    common = bool(args) and args[-1] == "common"
    if common:
        if name == "choice":
            raise ValueError("choice() takes no 'common'")
        args = args[:-1]
    vecs = [_vector(a, f"{name}() argument {i + 1}") for i, a in enumerate(args)]
    if name == "choice":
        if len(vecs) < 1:
            raise ValueError("choice() needs at least one alternative")
        if len({len(v) for v in vecs}) != 1:
            raise ValueError("choice(): the alternatives differ in length")
        return Dist("choice", vecs)
    want = {"normal": (2, 4), "uniform": (2,)}[name]
    if len(vecs) not in want:
        raise ValueError(f"{name}() takes {' or '.join(map(str, want))} arguments, "
                         f"got {len(vecs)}")
    n = max(len(v) for v in vecs)
    if any(len(v) not in (1, n) for v in vecs):
        raise ValueError(f"{name}(): vector arguments differ in length")
    d = Dist(name, vecs, common)
    b = [np.broadcast_to(np.asarray(v), (n,)) for v in vecs]
    if name == "normal":
        if np.any(b[1] <= 0):
            raise ValueError("normal(): sigma must be > 0")
        if len(vecs) == 4 and np.any(b[2] >= b[3]):
            raise ValueError("normal(): truncation needs lo < hi")
    elif np.any(b[0] > b[1]):
        raise ValueError("uniform(): needs lo <= hi")
    return d


# ---------------------------------------------------------------------------------------
# Requirements: a small expression language over summary.json keys (no eval)
_UNITS = {"s": ("time", 1.0), "min": ("time", 60.0), "h": ("time", 3600.0),
          "orbit": ("time", None), "deg": ("angle", 1.0), "rad": ("angle", 180 / math.pi),
          "deg/s": ("rate", 1.0), "rad/s": ("rate", 180 / math.pi), "-": (None, 1.0)}
_TOKEN = re.compile(rf"\s*(?:(?P<num>{_NUM[5:]})(?:\s*(?P<unit>deg/s|rad/s|orbit|min|deg|rad|s|h)(?![\w/]))?"
                    r"|(?P<op><=|>=|==|!=|[<>()+\-*/])|(?P<name>[A-Za-z_][A-Za-z0-9_]*))")


def _a(noun):
    return ("an " if noun[0] in "aeiou" else "a ") + noun


def key_dimension(name):
    """What a summary key's name says its unit is (the summary names end in it)."""
    if name.endswith("_deg_s"):
        return "rate"
    if name.endswith("_deg"):
        return "angle"
    if name.endswith("_s"):
        return "time"
    return None


class Expr:
    """A parsed requirement; evaluate(summary) -> bool (a missing or null key: False)."""

    def __init__(self, text, names):
        self.text, self.names = text, names
        self.toks, self.pos = self._lex(text), 0
        self.used = set()
        self.tree = self._or()
        if self.pos != len(self.toks):
            raise ValueError(f"unexpected '{self.toks[self.pos][1]}'")
        if self.tree[0] not in ("cmp", "and", "or", "not"):
            raise ValueError("a requirement must be a comparison (e.g. x < 3 s)")

    @staticmethod
    def _lex(text):
        toks, i = [], 0
        while i < len(text):
            if text[i:].strip() == "":
                break
            m = _TOKEN.match(text, i)
            if not m or m.end() == i:
                raise ValueError(f"cannot read '{text[i:].strip()}'")
            if m.group("num") is not None:
                toks.append(("num", (float(m.group("num")), m.group("unit"))))
            elif m.group("op"):
                toks.append(("op", m.group("op")))
            else:
                toks.append(("name", m.group("name")))
            i = m.end()
        return toks

    def _peek(self):
        return self.toks[self.pos] if self.pos < len(self.toks) else (None, None)

    def _eat(self, val):
        t = self._peek()
        if t[1] != val:
            raise ValueError(f"expected '{val}'" + (f" at '{t[1]}'" if t[1] else " at the end"))
        self.pos += 1

    @staticmethod
    def _truth(n, op):
        if n[0] not in ("cmp", "and", "or", "not"):
            raise ValueError(f"'{op}' needs comparisons on both sides")
        return n

    def _or(self):
        n = self._and()
        while self._peek() == ("name", "or"):
            self.pos += 1
            n = ("or", self._truth(n, "or"), self._truth(self._and(), "or"))
        return n

    def _and(self):
        n = self._not()
        while self._peek() == ("name", "and"):
            self.pos += 1
            n = ("and", self._truth(n, "and"), self._truth(self._not(), "and"))
        return n

    def _not(self):
        if self._peek() == ("name", "not"):
            self.pos += 1
            return ("not", self._truth(self._not(), "not"))
        a = self._sum()
        t = self._peek()
        if t[0] == "op" and t[1] in ("<", "<=", ">", ">=", "==", "!="):
            self.pos += 1
            b = self._sum()
            da, db = self._dim(a), self._dim(b)
            if da != db and None not in (da, db):
                raise ValueError(f"compares {_a(da)} with {_a(db)}")
            if da != db:
                raise ValueError(f"compares {_a(da or db)} with a number without its unit "
                                 f"(units: {', '.join(u for u in _UNITS if u != '-')})")
            return ("cmp", t[1], a, b)
        return a

    def _sum(self):
        n = self._prod()
        while self._peek() in (("op", "+"), ("op", "-")):
            op = self._peek()[1]
            self.pos += 1
            m = self._prod()
            if self._dim(n) != self._dim(m):
                raise ValueError(f"'{op}' of a {self._dim(n) or 'number'} and a "
                                 f"{self._dim(m) or 'number'}")
            n = ("bin", op, n, m)
        return n

    def _prod(self):
        n = self._unary()
        while self._peek() in (("op", "*"), ("op", "/")):
            op = self._peek()[1]
            self.pos += 1
            m = self._unary()
            if self._dim(m) is not None and (op == "/" or self._dim(n) is not None):
                raise ValueError(f"'{op}' by a {self._dim(m)} (only by plain numbers)")
            n = ("bin", op, n, m)
        return n

    def _unary(self):
        t = self._peek()
        if t == ("op", "-"):
            self.pos += 1
            return ("neg", self._unary())
        if t == ("op", "("):
            self.pos += 1
            n = self._or()
            self._eat(")")
            return n
        if t[0] == "num":
            self.pos += 1
            v, unit = t[1]
            nxt = self._peek()
            if nxt[0] == "name" and nxt[1] not in ("and", "or", "not"):
                raise ValueError(f"unknown unit '{nxt[1]}' (units: "
                                 f"{', '.join(u for u in _UNITS if u != '-')})")
            return ("num", v, unit or "-")
        if t == ("name", "abs"):
            self.pos += 1
            self._eat("(")
            n = self._sum()
            self._eat(")")
            return ("abs", n)
        if t[0] == "name" and t[1] not in ("and", "or", "not"):
            self.pos += 1
            if t[1] not in self.names:
                raise ValueError(f"'{t[1]}' is not a summary.json figure (known: "
                                 f"{', '.join(sorted(self.names))})")
            self.used.add(t[1])
            return ("key", t[1])
        raise ValueError("expected a number, a summary key or '('" +
                         (f" at '{t[1]}'" if t[1] else " at the end"))

    def _dim(self, n):
        if n[0] == "num":
            return _UNITS[n[2]][0]
        if n[0] == "key":
            return key_dimension(n[1])
        if n[0] in ("neg", "abs"):
            return self._dim(n[1])
        if n[0] == "bin":  # + and - have equal dimensions, * and / one plain number
            return self._dim(n[2]) or self._dim(n[3])
        return "truth value"

    def evaluate(self, s):
        try:
            return bool(self._ev(self.tree, s))
        except _Missing:
            return False

    def margin(self, s):
        """How far a comparison is from failing, in its own units (positive: passed by that
        much; for `a < b` it is b - a, for `a > b` a - b); None for a compound expression or
        ==/!=, -inf when a figure is missing (the worst)."""
        n = self.tree
        if n[0] != "cmp" or n[1] in ("==", "!="):
            return None
        try:
            a, b = self._ev(n[2], s), self._ev(n[3], s)
        except _Missing:
            return -math.inf
        return float(b - a) if n[1] in ("<", "<=") else float(a - b)

    def _ev(self, n, s):
        k = n[0]
        if k == "num":
            f = _UNITS[n[2]][1]
            if f is None:  # orbit: this run's period
                f = s.get("orbit_period_s")
                if not isinstance(f, (int, float)) or not math.isfinite(f):
                    raise _Missing()
            return n[1] * f
        if k == "key":
            v = s.get(n[1])
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise _Missing()
            return v
        if k == "neg":
            return -self._ev(n[1], s)
        if k == "abs":
            return abs(self._ev(n[1], s))
        if k == "bin":
            a, b = self._ev(n[2], s), self._ev(n[3], s)
            return {"+": a + b, "-": a - b, "*": a * b}.get(n[1]) if n[1] != "/" else \
                (a / b if b else math.inf)
        if k == "cmp":
            a, b = self._ev(n[2], s), self._ev(n[3], s)
            return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "==": a == b,
                    "!=": a != b}[n[1]]
        if k == "not":
            return not self.evaluate_node(n[1], s)
        if k == "and":
            return self.evaluate_node(n[1], s) and self.evaluate_node(n[2], s)
        return self.evaluate_node(n[1], s) or self.evaluate_node(n[2], s)

    def evaluate_node(self, n, s):
        try:
            return bool(self._ev(n, s))
        except _Missing:
            return False


class _Missing(Exception):
    pass


def summary_figures():
    """The numeric keys of summary.json, from tools/adcs_harness/run/sil_run.py's summarize itself."""
    from adcs_harness.run import sil_run

    class AnyFig(dict):
        def __missing__(self, k):
            return 0.0
    s = sil_run.summarize(AnyFig(), {}, "x", "memq", 0.0, {})
    # text that summarize copies from run_stats.json without a value to show for it here
    names = {k for k, v in s.items()
             if not isinstance(v, (str, list)) and k not in ("error", "backend")}
    # a ground-stand run's figures (tools/adcs_harness/run/stand_run.py), from its own function on two rows
    import numpy as np
    from adcs_harness.run import stand_run
    two = np.zeros(2)
    st = stand_run.figures({"t": np.array([0.0, 1.0]), "phi": two, "phidot": two,
                            "energy": np.ones(2), "m_cmd": two},
                           {"omega0_rad_s": 1.0, "phi0_rad": 0.0, "model": "exact"})
    return names | {k for k, v in st.items() if not isinstance(v, str)}


# ---------------------------------------------------------------------------------------
# The campaign file
@dataclass
class Setting:
    key: str
    line: int
    unit: str
    dist: Dist = None      # None: a constant
    text: str = ""         # the constant's value text
    fault: str = None      # fault.<s>.<n> group it belongs to


@dataclass
class Requirement:
    name: str
    line: int
    expr: Expr
    probability: float = None
    prob_line: int = None


@dataclass
class Campaign:
    path: Path
    name: str
    scenario: Path = None
    runs: int = None
    seed: int = None
    batch: int = None
    timeout_s: float = 600.0
    figures: tuple = None  # campaign.figures (None: mc_report.KEY_FIGURES)
    settings: list = field(default_factory=list)
    faults: dict = field(default_factory=dict)   # group -> (probability, line)
    requirements: list = field(default_factory=list)
    lines: dict = field(default_factory=dict)    # campaign.* key -> line

    def where(self, line, key):
        return f"{self.path}:{line}: {key}"

    def columns(self):
        """The dispersed inputs' column names, in file order."""
        cols = []
        for s in self.settings:
            if s.dist is not None:
                n = s.dist.size()
                cols += [s.key] if n == 1 else [f"{s.key}[{i}]" for i in range(n)]
                if s.dist.kind == "direction":  # the drawn magnitude: the input that matters
                    cols.append(f"{s.key}.magnitude")
        cols += [f"{g}.active" for g in self.faults]
        return cols

    def draw(self, index):
        """Run index -> (noise seed, {column: value}, scenario lines).  Every draw is made
        whether or not its fault applies, so one fault's outcome never shifts another's."""
        disp, noise = np.random.SeedSequence(self.seed, spawn_key=(index,)).spawn(2)
        noise_seed = int(noise.generate_state(1, np.uint32)[0])
        rng = np.random.Generator(np.random.PCG64(disp))
        active = {g: bool(rng.random() < p) for g, (p, _) in self.faults.items()}
        inputs, lines = {}, []
        for s in self.settings:
            if s.dist is not None:
                v = s.dist.draw(rng)
                if len(v) == 1:
                    inputs[s.key] = v[0]
                else:
                    inputs.update({f"{s.key}[{i}]": x for i, x in enumerate(v)})
                if s.dist.kind == "direction":
                    inputs[f"{s.key}.magnitude"] = math.sqrt(sum(x * x for x in v))
                text = " ".join(f"{x:.17g}" for x in v)
            else:
                text = s.text
            if s.fault is None or active[s.fault]:
                lines.append((s, f"{s.key} = {text} {s.unit}".rstrip()))
        inputs.update({f"{g}.active": a for g, a in active.items()})
        return noise_seed, inputs, lines

    def scenario_text(self, index):
        """-> (noise seed, inputs, the generated scenario's text)."""
        seed, inputs, lines = self.draw(index)
        return seed, inputs, "\n".join(self.head(index, seed) + [t for _, t in lines]) + "\n"

    def head(self, index, seed):
        return [f"# {self.name} run {index} (tools/adcs_harness/campaign/mc.py; campaign {self.path})",
                f"include = {self.scenario}", f"run.seed = {seed} -"]

    def probe_lines(self):
        """Every setting of the file (each fault applied), for validate_keys."""
        rng = np.random.default_rng(0)
        return [(s, f"{s.key} = " + (" ".join(f"{x:.17g}" for x in s.dist.draw(rng))
                                     if s.dist is not None else s.text) + f" {s.unit}")
                for s in self.settings]


CAMPAIGN_KEYS = {"campaign.scenario", "campaign.runs", "campaign.seed", "campaign.batch",
                 "campaign.timeout", "campaign.figures"}
_TIME = {"s": 1.0, "min": 60.0, "h": 3600.0}
_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_.]*$")
_FAULT = re.compile(r"^(fault\.[a-z]+\.\d+)\.([a-z_]+)$")


def _split_unit(value):
    """'normal(1, 2) kg*m^2' -> ('normal(1, 2)', 'kg*m^2'); a constant is kept verbatim
    (the scenario parser reads its unit)."""
    v = value.strip()
    m = re.match(r"^([a-z_]+)\s*\(", v)
    if not m:
        return v, ""
    depth = 0
    for i, ch in enumerate(v):
        depth += (ch == "(") - (ch == ")")
        if depth == 0 and ch == ")":
            return v[:i + 1], v[i + 1:].strip()
    return v, ""


def parse(path, runs=None, summary_names=None, warn=print):
    """Read and validate a campaign (syntax, distributions, requirements); the scenario keys
    themselves are checked by validate_keys.  runs overrides campaign.runs; warn(msg) says
    what that override makes undemonstrable."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise CampaignError(f"{path}: cannot read the campaign file: {e.strerror}")
    c = Campaign(path=path, name=path.stem)
    names = summary_names if summary_names is not None else summary_figures()
    seen = {}
    reqs = {}
    for no, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if "=" not in line:
            raise CampaignError(f"{path}:{no}: expected 'key = value unit'")
        key, value = (x.strip() for x in line.split("=", 1))
        if key.startswith("require.") and value.startswith("="):  # "==" in an expression
            raise CampaignError(f"{path}:{no}: expected 'key = value unit'")
        if not _KEY.match(key):
            raise CampaignError(f"{path}:{no}: '{key}' is not a key")
        if not value:
            raise CampaignError(f"{c.where(no, key)}: no value")
        if key in seen:
            raise CampaignError(f"{c.where(no, key)}: set twice (first on line {seen[key]})")
        seen[key] = no
        where = c.where(no, key)
        try:
            if key.startswith("campaign."):
                _campaign_key(c, key, value, no, names)
            elif key.startswith("require."):
                rest = key[len("require."):]
                if rest.endswith(".probability"):
                    rname = rest[:-len(".probability")]
                    p = _number(value, "-", "a probability")
                    if not 0 < p <= 1:
                        raise ValueError(f"{p:g} is not a probability in (0, 1]")
                    reqs.setdefault(rname, {})["p"] = (p, no)
                else:
                    if not rest or "." in rest:
                        raise ValueError("expected require.<name> or require.<name>.probability")
                    reqs.setdefault(rest, {})["expr"] = (Expr(value, names), no)
            elif _FAULT.match(key) and _FAULT.match(key).group(2) == "probability":
                p = _number(value, "-", "a probability")
                if not 0 <= p <= 1:
                    raise ValueError(f"{p:g} is not a probability in [0, 1]")
                c.faults[_FAULT.match(key).group(1)] = (p, no)
            else:
                body, unit = _split_unit(value)
                m = _CALL.match(body)
                dist = parse_dist(body) if m and m.group(1) in DIST_NAMES else None
                if m and dist is None:
                    raise ValueError(f"unknown distribution '{m.group(1)}' "
                                     f"(known: {', '.join(DIST_NAMES)})")
                if dist is not None and not unit:
                    raise ValueError("a dispersion needs its unit ('-' if dimensionless)")
                if key == "run.seed":
                    raise ValueError("the noise seed is derived per run from campaign.seed")
                fm = _FAULT.match(key)
                c.settings.append(Setting(key, no, unit, dist, body if dist is None else "",
                                          fm.group(1) if fm else None))
        except ValueError as e:
            raise CampaignError(f"{where}: {e}")
    for k in ("campaign.scenario", "campaign.runs", "campaign.seed"):
        if k not in c.lines:
            raise CampaignError(f"{path}: {k}: missing")
    for s in c.settings:
        if s.fault and s.fault not in c.faults:
            c.faults[s.fault] = (1.0, s.line)
    for g, (p, no) in c.faults.items():
        if not any(s.fault == g for s in c.settings):
            raise CampaignError(f"{c.where(no, g + '.probability')}: no {g}.* setting to apply")
    if runs is not None:
        if runs < 1:
            raise CampaignError(f"--runs {runs}: must be >= 1")
        c.runs = runs
    for rname, r in reqs.items():
        key = f"require.{rname}"
        if "expr" not in r:
            raise CampaignError(f"{c.where(r['p'][1], key + '.probability')}: no {key} "
                                f"expression for this probability")
        expr, no = r["expr"]
        if "p" not in r:
            raise CampaignError(f"{c.where(no, key)}: no {key}.probability (the probability "
                                f"the requirement must hold with)")
        p, pno = r["p"]
        best = 0.05 ** (1.0 / c.runs)  # Clopper-Pearson lower bound of n/n passes
        if best < p:
            need = math.ceil(math.log(0.05) / math.log(p)) if p < 1 else None
            # the file's own run count makes the requirement impossible: an error; a smaller
            # --runs (a quick look) only warns, the verdict then says "not demonstrated"
            (warn if runs is not None else _raise)(
                f"{c.where(pno, key + '.probability')}: {p:g} cannot be demonstrated with "
                f"{c.runs} runs (even {c.runs}/{c.runs} passes give a 95 % lower bound of "
                f"{best:.4g}); " + (f"it needs at least {need} runs" if need else
                                    "no finite number of runs demonstrates 1"))
        c.requirements.append(Requirement(rname, no, expr, p, pno))
    return c


def _raise(msg):
    raise CampaignError(msg)


def _number(value, unit, what):
    parts = value.split()
    if len(parts) != 2 or parts[1] != unit:
        raise ValueError(f"expected {what} and the unit '{unit}'")
    try:
        return float(parts[0])
    except ValueError:
        raise ValueError(f"'{parts[0]}' is not a number")


def _campaign_key(c, key, value, no, names):
    if key not in CAMPAIGN_KEYS:
        raise ValueError(f"unknown campaign key (known: {', '.join(sorted(CAMPAIGN_KEYS))})")
    c.lines[key] = no
    if key == "campaign.figures":
        parts = value.split()
        if len(parts) < 2 or parts[-1] != "-":
            raise ValueError("expected summary.json figure names and the unit '-'")
        bad = [p for p in parts[:-1] if p not in names]
        if bad:
            raise ValueError(f"no summary.json figure {bad[0]!r} (known: "
                             f"{', '.join(sorted(names))})")
        c.figures = tuple(parts[:-1])
        return
    if key == "campaign.scenario":
        p = (c.path.parent / value).resolve()
        if not p.is_file():
            raise ValueError(f"no scenario file {p}")
        c.scenario = p
        return
    if key == "campaign.timeout":
        parts = value.split()
        if len(parts) != 2 or parts[1] not in _TIME:
            raise ValueError(f"expected a time and its unit ({', '.join(_TIME)})")
        c.timeout_s = float(parts[0]) * _TIME[parts[1]]
        if not c.timeout_s > 0:
            raise ValueError("must be > 0")
        return
    v = _number(value, "-", "an integer")
    if v != int(v) or v < (0 if key == "campaign.seed" else 1):
        raise ValueError(f"'{value.split()[0]}' is not a " +
                         ("non-negative" if key == "campaign.seed" else "positive") + " integer")
    setattr(c, key.split(".")[1], int(v))


def validate_keys(c, sil1):
    """Every setting through the C scenario parser (adcs_sil1 --check) in a probe scenario;
    its error is reported at the campaign line that produced the probe line."""
    import subprocess
    import tempfile
    workdir = tempfile.mkdtemp(prefix="mc-probe-")
    head, lines = c.head(0, 0), [(s, t.rstrip()) for s, t in c.probe_lines()]
    probe = Path(workdir) / f"{c.name}.probe.scn"
    probe.write_text("\n".join(head + [t for _, t in lines]) + "\n")
    r = subprocess.run([str(sil1), "--check", "--scenario", str(probe)],
                       capture_output=True, text=True)
    if r.returncode == 0:
        probe.unlink()
        os.rmdir(workdir)
        return
    msg = (r.stderr.strip().splitlines() or ["(no message)"])[-1]
    m = re.match(r"^[^:]*: (?P<file>[^:]+):(?P<line>\d+): (?P<rest>.*)$", msg)
    if m and Path(m.group("file")).name == probe.name:
        n = int(m.group("line")) - len(head) - 1
        if 0 <= n < len(lines):
            s = lines[n][0]
            rest = m.group("rest")
            if rest.startswith(s.key + ": "):
                rest = rest[len(s.key) + 2:]
            probe.unlink()
            os.rmdir(workdir)
            raise CampaignError(f"{c.where(s.line, s.key)}: {rest}")
    raise CampaignError(f"{c.path}: the scenario check failed: {msg} (probe scenario {probe})")
