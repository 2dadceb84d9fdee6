"""Export of a 200-s run as a ROS 2 bag (MCAP) against the run itself: prints numbers, asserts nothing.

    python benchmarks/bench_export.py [REPEATS]

For each scenario (200 s at 0.1 s: 2,001 samples): ``auvtrack run NAME --no-video`` as a fresh
process (what a user waits for: integration, CSV, pictures, report), the integration alone (its
``wall_time_s``), then the export: :func:`auvtrack.export.mcap_writer.export_mcap` in this process
(median of REPEATS: reading the run back and checking it, building the messages, CDR, zstd) and
``auvtrack export DIR`` as a fresh process (imports included).
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from auvtrack.export.mcap_writer import export_mcap

SCENARIOS = ("exercise3", "exercise3-dynamic", "remus100-autopilot")


def _process(*args: str) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "auvtrack", *args], capture_output=True, check=True)
    return time.perf_counter() - start


def main(repeats: int) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        for name in SCENARIOS:
            folder = Path(tmp) / name
            run = _process("run", name, "--t-final", "200", "--no-video", "--out", str(folder))
            summary = json.loads((folder / "summary.json").read_text())
            integration = summary["integration"]["wall_time_s"]
            times = []
            for _ in range(repeats):
                start = time.perf_counter()
                done = export_mcap(folder, folder / "bench.mcap")
                times.append(time.perf_counter() - start)
            export = statistics.median(times)
            command = _process("export", str(folder))
            size = (folder / "run.mcap").stat().st_size
            messages = sum(done.counts.values())
            print(f"{name:<20} {done.samples} samples, {len(done.counts)} topics, {messages:,} messages, "
                  f"{size / 1e6:.2f} MB")
            print(f"  run (process, no video) {run:6.2f} s   integration {integration:6.2f} s")
            print(f"  export in-process       {export:6.2f} s   = {export / run:5.1%} of the run "
                  f"({messages / export:,.0f} messages/s); as a process {command:.2f} s = {command / run:.1%}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
