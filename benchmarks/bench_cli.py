"""Latency of the commands that compute nothing: prints numbers, asserts nothing.

    python benchmarks/bench_cli.py [REPEATS]

Runs ``auvtrack --version``, ``list`` and ``show exercise3`` as fresh processes
(the cost a user pays at every call: interpreter start and imports) and prints
the median wall and CPU time of each.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time


def measure(args: list[str], repeats: int) -> tuple[float, float]:
    walls, cpus = [], []
    for _ in range(repeats):
        before = os.times()
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "auvtrack", *args], capture_output=True, check=True)
        walls.append(time.perf_counter() - start)
        after = os.times()
        cpus.append(after.children_user + after.children_system - before.children_user - before.children_system)
    return statistics.median(walls), statistics.median(cpus)


if __name__ == "__main__":
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    for args in (["--version"], ["list"], ["show", "exercise3"]):
        wall, cpu = measure(args, repeats)
        print(f"auvtrack {' '.join(args):<16} median of {repeats}: wall {wall * 1e3:6.0f} ms, CPU {cpu * 1e3:6.0f} ms")
