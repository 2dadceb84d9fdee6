"""The lecture's MATLAB program (pages 21-25), transliterated line by line to NumPy.

Nine states (CG pose and E position), 6x6 matrices built at every call, the
printed ref_traj and ``S\\(J'*(...))``: an independent implementation to check
the ``lecture-program`` scenario against, and the plain baseline the benchmark
times. Not part of the package.
"""

import numpy as np


def ref_traj(t):
    wmin = 0.1
    pa = np.array([0.0, 0.0, 0.0])
    pc = np.array([0.0, 0.0, -3.0])
    r = 2.0
    xr = pc[0] + r * np.sin(wmin * t)
    yr = pc[1] - r * np.cos(wmin * t)
    zr = pc[2] + 0.25 * wmin * t
    phir = np.arctan2(np.sqrt((xr - pa[0]) ** 2 + (yr - pa[1]) ** 2), zr - pa[2])
    thetar = 0.0
    psir = wmin * t
    dxr = r * np.cos(wmin * t)
    dyr = r * np.sin(wmin * t)
    dzr = 0.25 * wmin
    dphir = 1.0 / (1.0 + phir**2)
    dthetar = 0.0
    dpsir = wmin
    return xr, yr, zr, phir, thetar, psir, dxr, dyr, dzr, dphir, dthetar, dpsir


def kinematic_auv(t, s, epsilon=(0.5, 0.0, 0.0), lambdap=10.0):
    ex, ey, ez = epsilon
    x, y, z, phi, theta, psi, xe, ye, ze = s
    c, sn = np.cos, np.sin
    J1 = np.array([
        [c(theta) * c(psi),
         -c(phi) * sn(psi) + sn(phi) * sn(theta) * c(psi),
         sn(phi) * sn(psi) + c(phi) * sn(theta) * c(psi)],
        [c(theta) * sn(psi),
         c(phi) * c(psi) + sn(phi) * sn(theta) * sn(psi),
         -sn(phi) * c(psi) + c(phi) * sn(theta) * sn(psi)],
        [-sn(theta), sn(phi) * c(theta), c(phi) * c(theta)],
    ])
    J2 = np.array([
        [1, sn(phi) * sn(theta) / c(theta), c(phi) * sn(theta) / c(theta)],
        [0, c(phi), -sn(phi)],
        [0, sn(phi) / c(theta), c(phi) / c(theta)],
    ])
    S = np.array([
        [1, 0, 0, 0, ez, -ey],
        [0, 1, 0, -ez, 0, ex],
        [0, 0, 1, ey, -ex, 0],
        [0, 0, 0, 1, 0, 0],
        [0, 0, 0, 0, 1, 0],
        [0, 0, 0, 0, 0, 1],
    ], dtype=float)
    xr, yr, zr, pr, qr, rr, dxr, dyr, dzr, dpr, dqr, drr = ref_traj(t)
    eta1ed = np.array([xr, yr, zr, pr, qr, rr])
    deta1ed = np.array([dxr, dyr, dzr, dpr, dqr, drr])
    eta12e = np.array([xe, ye, ze, phi, theta, psi])
    J = np.zeros((6, 6))
    J[:3, :3] = J1
    J[3:, 3:] = J2
    vadt = np.linalg.solve(S, J.T @ (deta1ed + lambdap * np.eye(6) @ (eta1ed - eta12e)))
    p, q, r = vadt[3:]
    cross = np.array([q * ez - r * ey, r * ex - p * ez, p * ey - q * ex])
    ve = S @ vadt - np.concatenate([cross, np.zeros(3)])
    u, v, w, p, q, r = ve
    dsdt = np.zeros(9)
    dsdt[0:3] = J1 @ [u, v, w]
    dsdt[3:6] = J2 @ [p, q, r]
    dsdt[6:9] = J1 @ (np.array([u, v, w]) + cross)
    return dsdt


S0 = [-0.5, 0, 0, 0, 0, 0, 0, 0, 0]  # x0 = -epsilonx, E at the origin
