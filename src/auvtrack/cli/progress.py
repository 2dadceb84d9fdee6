"""Progress bars (tqdm) shown only when stderr is a terminal, so logs stay clean."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator

__all__ = ["progress_bar"]


@contextlib.contextmanager
def progress_bar(total: float, description: str, unit: str = "it") -> Iterator[Callable[[float], None]]:
    """Yield ``update(position)``, drawing a bar on a terminal and doing nothing elsewhere.

    Parameters
    ----------
    total : float
        Position at completion (simulated seconds, frames, ...).
    description : str
        Label of the bar.
    unit : str
        Unit of the position.
    """
    if not sys.stderr.isatty():
        yield lambda position: None
        return
    from tqdm import tqdm

    bar = tqdm(total=total, desc=description, unit=unit, leave=False, mininterval=0.2,
               bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.4g}/{total:.4g} {unit} [{elapsed}<{remaining}]")

    def update(position: float) -> None:
        bar.n = min(position, total)
        bar.update(0)  # redraws at most every mininterval

    try:
        yield update
    finally:
        bar.close()
