"""Cost of one evaluation of the 6-DOF model and of one allocation: prints numbers, asserts nothing.

    python benchmarks/bench_dynamics.py [CALLS]

Times ``VehicleModel.acceleration_list`` (the kernel a right-hand side calls,
lists of floats in and out), the array method ``acceleration`` and, for
comparison, the same model written with 6x6 NumPy arrays built at every call
(C by m2c, D(nu_r), g(eta), a linear solve), on a coupled model (full added
mass and damping) and a diagonal one; then the allocator's fast path (within
limits) and its saturated path (bounded least squares).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from auvtrack.dynamics.allocation import Allocator
from auvtrack.vehicles.model import VehicleModel


def per_call(fn, calls: int) -> float:
    """Best of 5 of the mean time per call, microseconds."""
    best = np.inf
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - start) / calls)
    return best * 1e6


def numpy_each_call(model: VehicleModel, eta, nu, tau):
    """The textbook right-hand side: matrices built per call, then ``np.linalg.solve``."""
    return np.linalg.solve(model.mass_matrix, tau - model.coriolis(nu) @ nu - model.damping(nu) @ nu
                           - model.restoring(eta))


def main(calls: int = 20000) -> None:
    rng = np.random.default_rng(0)
    a = rng.normal(size=(6, 6))
    models = {
        "coupled (full M_A, D_lin, D_quad)": VehicleModel(
            30.0, [0.2, 4.0, 4.0], [0.0, 0.0, 0.02], added_mass=a @ a.T, linear_damping=np.eye(6) + 0.1,
            quadratic_damping=np.eye(6) * 5 + 0.5),
        "diagonal (ROV-style)": VehicleModel(
            13.5, [0.26, 0.23, 0.37], [0, 0, 0], [0, 0, -0.01], volume=0.0134, rho=1000, gravity=9.82,
            added_mass=[6.36, 7.12, 18.68, 0.189, 0.135, 0.222], linear_damping=[13.7, 0, 33, 0, 0.8, 0],
            quadratic_damping=[141, 217, 190, 1.19, 0.47, 1.5]),
    }
    eta, nu, tau = rng.normal(size=6), rng.normal(size=6), rng.normal(size=6)
    e, n, t, vc = eta.tolist(), nu.tolist(), tau.tolist(), [0.1, 0.05, 0.0]
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}; best of 5 x {calls} calls, microseconds per call")
    for name, model in models.items():
        print(f"{name}:")
        print(f"  acceleration_list, no current        "
              f"{per_call(lambda m=model: m.acceleration_list(e, n, t), calls):7.2f}")
        print(f"  acceleration_list, constant current  "
              f"{per_call(lambda m=model: m.acceleration_list(e, n, t, vc), calls):7.2f}")
        print(f"  acceleration (arrays in and out)     "
              f"{per_call(lambda m=model: m.acceleration(eta, nu, tau, vc), calls):7.2f}")
        print(f"  6x6 NumPy matrices built per call    "
              f"{per_call(lambda m=model: numpy_each_call(m, eta, nu, tau), calls // 4):7.2f}")
    b = rng.normal(size=(6, 8))
    alloc = Allocator(b, -30 * np.ones(8), 30 * np.ones(8))
    small, large = rng.normal(size=6), rng.normal(size=6) * 300
    assert not alloc(small).saturated and alloc(large).saturated
    print("allocation, 6 x 8 B, +-30 N:")
    print(f"  within limits (pseudo-inverse)       {per_call(lambda: alloc(small), calls // 4):7.2f}")
    small_list = small.tolist()
    print(f"  within limits, allocate_list         {per_call(lambda: alloc.allocate_list(small_list), calls):7.2f}")
    print(f"  saturated (lsq_linear + QP)          {per_call(lambda: alloc(large), calls // 100):7.2f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20000)
