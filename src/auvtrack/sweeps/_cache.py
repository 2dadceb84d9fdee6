"""Keep Numba's disk cache of the sweep kernels honest across edits of their sibling modules.

Numba checks a cached function against the modification time of the file the function is in only,
but these kernels inline or link code from their siblings (the integrator links the laws; the laws
inline the sine and cosine). :func:`freshen` makes each file at least as new as what it uses, so an
edit of a sibling invalidates every cache that holds a copy of its code.
"""

from __future__ import annotations

import os
from pathlib import Path

#: The library's statements the kernels compile (:mod:`auvtrack.simulation.compiled`), relative to the package.
STATEMENTS = ("kinematics/products.py", "kinematics/rotations.py", "kinematics/velocities.py",
              "vehicles/forces.py", "dynamics/velocity_law.py")
#: Each kernel file and the files whose code its compiled functions contain, in dependency order
#: (paths relative to the package folder).
USES = (
    ("sweeps/_kernel_numba.py", ("sweeps/_trig_numba.py", *STATEMENTS)),
    ("sweeps/_dynamic_numba.py", ("sweeps/_kernel_numba.py", "sweeps/_trig_numba.py", *STATEMENTS)),
    ("sweeps/_integrator_numba.py", ("sweeps/_kernel_numba.py", "sweeps/_dynamic_numba.py", "sweeps/_trig_numba.py",
                                     "sweeps/_steps_numba.py", *STATEMENTS)),
)


def freshen(folder: Path = Path(__file__).parents[1]) -> None:
    """Touch each kernel file older than one it uses (a read-only install is left as it is).

    ``folder`` is the package's folder (``auvtrack/``).
    """
    for target, sources in USES:
        path = folder / target
        try:
            if max((folder / s).stat().st_mtime for s in sources) > path.stat().st_mtime:
                os.utime(path)
        except OSError:
            return
