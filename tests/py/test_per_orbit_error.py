"""tools/adcs_harness/run/per_orbit_error.py: the worst att_err_deg per orbit, orbits by the unwrapped u_rad."""
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOOL = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "run" / "per_orbit_error.py")]


def test_worst_per_orbit_follows_u_across_the_wrap(tmp_path):
    """3.5 turns of u in [-pi, pi), the error = 10 k + the phase: orbit k's worst is 10 k +
    its largest phase sample (the last before the turn)."""
    rows = ["t_s,u_rad,att_err_deg"]
    n = 70  # samples per orbit
    for j in range(int(3.5 * n)):
        u = -math.pi + 0.3 + 2 * math.pi * j / n
        wrapped = (u + math.pi) % (2 * math.pi) - math.pi
        k = j // n
        rows.append(f"{j},{wrapped!r},{10 * k + (j % n) / n!r}")
    (tmp_path / "sil.csv").write_text("\n".join(rows) + "\n")
    p = subprocess.run(TOOL + [str(tmp_path)], capture_output=True, text=True, check=True)
    got = [float(ln.split()[1]) for ln in p.stdout.splitlines()[1:]]
    assert got == [round(10 * k + (n - 1) / n, 2) for k in range(3)] + [round(30 + (n / 2 - 1) / n, 2)]
    p = subprocess.run(TOOL + [str(tmp_path), "--orbits", "1", "7"], capture_output=True,
                       text=True, check=True)
    assert p.stdout.split() == ["orbit", "max_att_err_deg", "1", "10.99", "7", "nan"]


def test_errors_are_one_line(tmp_path):
    (tmp_path / "sil.csv").write_text("t_s,x\n1,2\n")
    for arg in (tmp_path, tmp_path / "none.csv"):
        p = subprocess.run(TOOL + [str(arg)], capture_output=True, text=True)
        assert p.returncode == 1 and p.stderr.startswith("per_orbit_error: ")
        assert "Traceback" not in p.stderr and len(p.stderr.splitlines()) == 1
