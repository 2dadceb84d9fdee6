"""The longest runs valid-looking scenario files can cause under the default budgets: prints numbers, asserts nothing.

    python benchmarks/bench_worst_case.py [--no-video]

Each document is accepted by ``auvtrack check``; each is run with
``python -m auvtrack run`` (a fresh process, as a user would) and the total wall
time printed, with the exit status and the run's own message:

* ``fast``: a reference varying at 1e6 rad/s with ``max_step = inf`` (the
  solver takes tiny steps until the wall-time budget ends it);
* ``stiff``: gain 1e6 with ``max_step = inf`` (an explicit method on a stiff loop);
* ``heavy``: three expressions near the expression caps (about 1 ms per
  evaluation), ``t_final`` and ``sample`` giving the full 100 000 rows (the budget
  is shared by integration and sampling; then the CSV, the pictures, the report
  and the video).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BASE = """\
[vehicle]
control_point = [0.5, 0.0, 0.0]
actuated = ["u", "v", "w", "p", "q", "r"]
controlled = ["x", "y", "z", "phi", "theta", "psi"]
[controller]
gain = {gain}
[reference]
path = "expression"
x = "{x}"
y = "{y}"
z = "0.1*t"
attitude = "fixed"
[simulation]
t_final = {t_final}
sample = {sample}
{extra}
"""
HEAVY = "sin(exp(cos(tan(sinh(atan(exp(sin(cos(log(sqrt(t*t+1)))))))))))"
DOCUMENTS = {
    "fast": dict(gain=5.0, x="sin(1000000*t)", y="0.1*t", t_final=200.0, sample=0.1, extra="max_step = inf"),
    "stiff": dict(gain=1e6, x="cos(0.1*t)", y="sin(0.1*t)", t_final=200.0, sample=0.1, extra="max_step = inf"),
    "heavy": dict(gain=5.0, x=HEAVY, y=HEAVY.replace("sin(cos", "cos(sin"), t_final=9999.0, sample=0.1,
                  extra=""),
}


def main() -> None:
    extra = sys.argv[1:]
    with tempfile.TemporaryDirectory() as tmp:
        for name, fields in DOCUMENTS.items():
            f = Path(tmp) / f"{name}.toml"
            f.write_text(BASE.format(**fields))
            check = subprocess.run([sys.executable, "-m", "auvtrack", "check", str(f)], capture_output=True,
                                   text=True)
            start = time.perf_counter()
            out = subprocess.run([sys.executable, "-m", "auvtrack", "run", str(f), "--out", str(Path(tmp) / name),
                                  *extra], capture_output=True, text=True)
            wall = time.perf_counter() - start
            summary = Path(tmp) / name / "summary.json"
            message = json.loads(summary.read_text())["message"] if summary.exists() else out.stderr.strip()
            print(f"{name:6s} check exit {check.returncode}  run exit {out.returncode}  {wall:6.1f} s  {message}")


if __name__ == "__main__":
    main()
