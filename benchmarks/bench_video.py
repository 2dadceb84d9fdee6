"""Speed of the pictures: prints numbers, asserts nothing.

    python benchmarks/bench_video.py [SCENARIO]

Renders the default animation (600 frames, 960 x 720, 30 fps, H.264) of a
200-s run, then the GIF, the PNGs and the report, and prints the time of each,
the frame count and the file sizes.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import auvtrack
from auvtrack.views.animation import animation_for
from auvtrack.views.plotting import save_all
from auvtrack.views.report import write_report


def main(name: str = "exercise3") -> None:
    result = auvtrack.simulate(auvtrack.load(name))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for fmt in ("mp4", "gif"):
            start = time.perf_counter()
            anim = animation_for(result, fmt)
            path = anim.write(folder / f"animation.{fmt}")
            elapsed = time.perf_counter() - start
            print(f"{name}: animation.{fmt}: {len(anim)} frames {anim.size[0]}x{anim.size[1]} in {elapsed:.2f} s "
                  f"({elapsed / len(anim) * 1e3:.1f} ms/frame), {path.stat().st_size / 1e6:.2f} MB")
        start = time.perf_counter()
        pngs = save_all(result, folder)
        print(f"{name}: {len(pngs)} PNGs in {time.perf_counter() - start:.2f} s")
        start = time.perf_counter()
        page = write_report(result, folder / "report.html")
        print(f"{name}: report.html in {time.perf_counter() - start:.2f} s, {page.stat().st_size / 1e6:.2f} MB")


if __name__ == "__main__":
    main(*sys.argv[1:])
