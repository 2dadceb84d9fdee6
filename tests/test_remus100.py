"""REMUS 100: accelerations against an independent scalar transcription of the published equations,
plus physical facts (published mass and thrust, passivity, trim speed, actuator lags)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from auvtrack.errors import ConfigError
from auvtrack.vehicles import remus100
from auvtrack.vehicles.remus.model import Remus100

# --------------------------------------------------------------------------------------------
# An independent, loop-based transcription of Fossen 2021 section 8.4.2 as coded in
# PythonVehicleSimulator (dynamics.md, REMUS 100 section). Everything in plain floats and lists.
# --------------------------------------------------------------------------------------------
RHO, G, L, DIAM = 1026.0, 9.81, 1.6, 0.19
A, B = L / 2, DIAM / 2


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]


def matvec(a, x):
    return [sum(a[i][k] * x[k] for k in range(len(x))) for i in range(len(a))]


def transpose(a):
    return [list(row) for row in zip(*a)]


def smtrx(a):
    return [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]


def solve(a, b):
    """Gaussian elimination with partial pivoting."""
    n = len(b)
    m = [list(a[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(m[i][c]))
        m[c], m[p] = m[p], m[c]
        for i in range(c + 1, n):
            f = m[i][c] / m[c][c]
            for j in range(c, n + 1):
                m[i][j] -= f * m[c][j]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (m[i][n] - sum(m[i][j] * x[j] for j in range(i + 1, n))) / m[i][i]
    return x


def mass_matrices():
    m = 4 / 3 * math.pi * RHO * A * B**2
    ix, iy = 2 / 5 * m * B**2, 1 / 5 * m * (A**2 + B**2)
    rg = [0.0, 0.0, 0.02]
    # H(r)^T M_CG H(r), H = [[I, S(r)^T], [0, I]]
    h = [[float(i == j) for j in range(6)] for i in range(6)]
    st = transpose(smtrx(rg))
    for i in range(3):
        for j in range(3):
            h[i][3 + j] = st[i][j]
    mcg = [[0.0] * 6 for _ in range(6)]
    for i, v in enumerate([m, m, m, ix, iy, iy]):
        mcg[i][i] = v
    mrb = matmul(matmul(transpose(h), mcg), h)
    e = math.sqrt(1 - (B / A) ** 2)
    lg = math.log((1 + e) / (1 - e))
    alpha0 = 2 * (1 - e**2) / e**3 * (0.5 * lg - e)
    beta0 = 1 / e**2 - (1 - e**2) / (2 * e**3) * lg
    k1, k2 = alpha0 / (2 - alpha0), beta0 / (2 - beta0)
    kp = e**4 * (beta0 - alpha0) / ((2 - e**2) * (2 * e**2 - (2 - e**2) * (beta0 - alpha0)))
    ma = [[0.0] * 6 for _ in range(6)]
    for i, v in enumerate([m * k1, m * k2, m * k2, 0.3 * ix, kp * iy, kp * iy]):
        ma[i][i] = v
    return m, mrb, ma


def m2c(mm, nu):
    mm = [[0.5 * (mm[i][j] + mm[j][i]) for j in range(6)] for i in range(6)]
    a = [sum(mm[i][k] * nu[k] for k in range(6)) for i in range(3)]
    b = [sum(mm[3 + i][k] * nu[k] for k in range(6)) for i in range(3)]
    sa, sb = smtrx(a), smtrx(b)
    c = [[0.0] * 6 for _ in range(6)]
    for i in range(3):
        for j in range(3):
            c[i][3 + j] = -sa[i][j]
            c[3 + i][j] = -sa[i][j]
            c[3 + i][3 + j] = -sb[i][j]
    return c


def hoerner_half():
    # Hoerner's curve between its digitised points (0.4933, 1.2108) and (0.5585, 1.0836), at B/2T = 0.5
    return 1.2108 + (0.5 - 0.4933) / (0.5585 - 0.4933) * (1.0836 - 1.2108)


def reference_acceleration(eta, nu, controls, current):
    m, mrb, ma = mass_matrices()
    mm = [[mrb[i][j] + ma[i][j] for j in range(6)] for i in range(6)]
    w = m * G  # = B
    # current, turned by the heading only; its derivative from r (the published form)
    psi = eta[5]
    uc = current[0] * math.cos(psi) + current[1] * math.sin(psi)
    vc = -current[0] * math.sin(psi) + current[1] * math.cos(psi)
    nu_r = [nu[0] - uc, nu[1] - vc, nu[2] - current[2], nu[3], nu[4], nu[5]]
    dnu_c = [nu[5] * vc, -nu[5] * uc, 0, 0, 0, 0]
    u_speed = math.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2)
    u_r = math.sqrt(nu_r[0] ** 2 + nu_r[1] ** 2 + nu_r[2] ** 2)
    lim = [math.radians(15), math.radians(15), 1525.0]
    d_r, d_s, n = (max(-lim[i], min(lim[i], controls[i])) for i in range(3))
    # propeller
    dp, n_rps, va = 0.14, n / 60, 0.944 * u_speed
    if n_rps > 0:
        kt = 0.4566 + (0.1798 - 0.4566) / 0.6632 * va / (n_rps * dp)
        kq = 0.0700 + (0.0312 - 0.0700) / 0.6632 * va / (n_rps * dp)
    else:
        kt, kq = 0.4566, 0.0700
    thrust = RHO * dp**4 * kt * abs(n_rps) * n_rps
    torque = RHO * dp**5 * kq * abs(n_rps) * n_rps
    # Coriolis with the published C_A entries zeroed
    crb, ca = m2c(mrb, nu_r), m2c(ma, nu_r)
    for i, j in [(1, 5), (3, 5), (1, 6), (2, 6)]:
        ca[i - 1][j - 1] = ca[j - 1][i - 1] = 0.0
    c = [[crb[i][j] + ca[i][j] for j in range(6)] for i in range(6)]
    # damping from time constants, surge and sway faded by exp(-3 U_r)
    wr, wp = math.sqrt(w * 0.02 / mm[3][3]), math.sqrt(w * 0.02 / mm[4][4])
    dd = [mm[0][0] / 20 * math.exp(-3 * u_r), mm[1][1] / 20 * math.exp(-3 * u_r), mm[2][2] / 20,
          mm[3][3] * 2 * 0.3 * wr, mm[4][4] * 2 * 0.8 * wp, mm[5][5] / 1]
    # hull lift and drag
    s = 0.7 * L * DIAM
    cd0 = 0.42 * math.pi * B**2 / s
    alpha = math.atan2(nu_r[2], nu_r[0])
    ar = DIAM**2 / s
    cl = math.pi * ar / (1 + math.sqrt(1 + (ar / 2) ** 2)) * alpha
    cd = cd0 + cl**2 / (math.pi * 0.7 * ar)
    fd, fl = 0.5 * RHO * u_r**2 * s * cd, 0.5 * RHO * u_r**2 * s * cl
    x_ld = math.cos(alpha) * -fd - math.sin(alpha) * -fl
    z_ld = math.sin(alpha) * -fd + math.cos(alpha) * -fl
    # cross-flow strips, 21 stations from the stern, each L/20
    cdh, y_cf, n_cf, x = hoerner_half(), 0.0, 0.0, -L / 2
    for _ in range(21):
        q = nu_r[1] + x * nu_r[5]
        y_cf -= 0.5 * RHO * DIAM * cdh * abs(q) * q * L / 20
        n_cf -= 0.5 * RHO * DIAM * cdh * x * abs(q) * q * L / 20
        x += L / 20
    # restoring forces, CG 2 cm below O, W = B
    ph, th = eta[3], eta[4]
    g = [0, 0, 0, 0.02 * w * math.cos(th) * math.sin(ph), 0.02 * w * math.sin(th), 0]
    # fins at x = -a, two fins of 0.00665 m^2 each per surface
    af = 2 * 0.00665
    uh2, uv2 = nu_r[0] ** 2 + nu_r[1] ** 2, nu_r[0] ** 2 + nu_r[2] ** 2
    y_r = -0.5 * RHO * uh2 * af * 0.5 * d_r
    z_s = -0.5 * RHO * uv2 * af * 0.7 * d_s
    x_fin = -0.5 * RHO * uh2 * af * 0.5 * d_r**2 - 0.5 * RHO * uv2 * af * 0.7 * d_s**2
    tau = [0.9 * thrust + x_fin + x_ld, y_r + y_cf, z_s + z_ld, torque / 10, A * z_s, -A * y_r + n_cf]
    cnu = matvec(c, nu_r)
    rhs = [tau[i] - cnu[i] - dd[i] * nu_r[i] - g[i] for i in range(6)]
    acc = solve(mm, rhs)
    return [acc[i] + dnu_c[i] for i in range(6)]


def random_state(rng):
    eta = np.concatenate([rng.uniform(-50, 50, 3), rng.uniform(-0.6, 0.6, 2), rng.uniform(-np.pi, np.pi, 1)])
    nu = np.concatenate([rng.uniform(-1, 3, 1), rng.uniform(-0.5, 0.5, 2), rng.uniform(-0.4, 0.4, 3)])
    controls = np.array([rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-1800, 1800)])
    current = np.concatenate([rng.uniform(-0.8, 0.8, 2), [0.0]])
    return eta, nu, controls, current


def test_accelerations_match_the_published_equations_at_random_states():
    rng = np.random.default_rng(11)
    model = remus100()
    for _ in range(300):
        eta, nu, controls, current = random_state(rng)
        got = model.acceleration(eta, nu, controls, current)
        want = np.array(reference_acceleration(list(eta), list(nu), list(controls), list(current)))
        assert np.allclose(got, want, rtol=1e-10, atol=1e-10 * np.abs(want).max()), (eta, nu, controls, current)


def test_default_current_is_still_water():
    model, rng = remus100(), np.random.default_rng(3)
    eta, nu, controls, _ = random_state(rng)
    assert np.array_equal(model.acceleration(eta, nu, controls), model.acceleration(eta, nu, controls, [0, 0, 0]))


def test_published_mass_and_thrust():
    model = remus100()
    assert model.mass == pytest.approx(31.03, abs=0.005)
    # dynamics.md: at 1525 rpm the net thrust is about 105 N at rest and 41 N at 2.5 m/s
    assert model.propeller.forces(1525, 0.0)[0] == pytest.approx(105, abs=0.5)
    assert model.propeller.forces(1525, 2.5)[0] == pytest.approx(41, abs=0.3)
    # KT at the design point J_a,max = 0.944 * 2.5 / (0.14 * 1525/60) is KT_max: thrust = rho D^4 KT_max n^2 (1-t)
    assert model.propeller.forces(1525, 2.5)[0] == pytest.approx(0.9 * 1026 * 0.14**4 * 0.1798 * (1525 / 60) ** 2,
                                                                rel=1e-4)


def test_controls_are_clipped_to_the_published_limits():
    model, rng = remus100(), np.random.default_rng(5)
    eta, nu, _, current = random_state(rng)
    limit = np.array([np.radians(15), -np.radians(15), 1525.0])
    beyond = np.array([0.5, -0.9, 3000.0])
    assert np.array_equal(model.acceleration(eta, nu, beyond, current), model.acceleration(eta, nu, limit, current))


def _mechanical_energy(model, eta, nu):
    # kinetic 1/2 nu^T M nu plus the potential of weight at the CG (2 cm below O) and buoyancy at O:
    # V = -W z_g cos(theta) cos(phi)  (NED, z down)
    return 0.5 * nu @ model.mass_matrix @ nu - model.weight * 0.02 * np.cos(eta[4]) * np.cos(eta[3])


def _eta_dot(eta, nu):
    from auvtrack.kinematics.rotations import jacobian
    return jacobian(eta[3:]) @ nu


def test_passive_vehicle_loses_energy_at_every_state():
    # No current, no thrust, fins centred: the hull, damping and Coriolis terms can only dissipate.
    model, rng = remus100(), np.random.default_rng(7)
    for _ in range(200):
        eta, nu, _, _ = random_state(rng)
        acc = model.acceleration(eta, nu, [0.0, 0.0, 0.0])
        h = 1e-6
        e_dot = (_mechanical_energy(model, eta + h * _eta_dot(eta, nu), nu + h * acc)
                 - _mechanical_energy(model, eta - h * _eta_dot(eta, nu), nu - h * acc)) / (2 * h)
        assert e_dot < 1e-6


def test_passive_vehicle_energy_decays_along_a_run():
    model = remus100()
    eta0 = np.array([0, 0, 10, 0.3, -0.4, 1.0])
    nu0 = np.array([2.0, 0.3, -0.2, 0.5, 0.2, -0.3])

    def f(t, x):
        return np.concatenate([_eta_dot(x[:6], x[6:]), model.acceleration(x[:6], x[6:], [0, 0, 0])])

    sol = solve_ivp(f, (0, 20), np.concatenate([eta0, nu0]), rtol=1e-8, atol=1e-10, t_eval=np.linspace(0, 20, 41))
    energy = [_mechanical_energy(model, x[:6], x[6:]) for x in sol.y.T]
    assert np.all(np.diff(energy) < 1e-9)
    kinetic0 = 0.5 * nu0 @ model.mass_matrix @ nu0
    assert energy[0] - energy[-1] > 0.5 * kinetic0  # it has really decayed, not just not grown


def test_trim_speed_at_full_rpm_in_still_water():
    # Straight and level at 1525 rpm: net thrust (1-t) rho D^4 (KT_0 n^2 + s V_a/D n) balances the hull drag
    # 1/2 rho U^2 S CD_0 (linear surge damping has faded to exp(-3U) of itself). Solve that quadratic
    # independently, then run the model from rest.
    n = 1525 / 60
    k = 0.9 * 1026 * 0.14**4
    slope = (0.1798 - 0.4566) / 0.6632
    s = 0.7 * 1.6 * 0.19
    drag = 0.5 * 1026 * s * 0.42 * math.pi * 0.095**2 / s
    a2, a1, a0 = drag, -k * slope * 0.944 / 0.14 * n, -k * 0.4566 * n * n
    u_balance = (-a1 + math.sqrt(a1 * a1 - 4 * a2 * a0)) / (2 * a2)
    model = remus100()

    def f(t, x):
        return np.concatenate([_eta_dot(x[:6], x[6:]), model.acceleration(x[:6], x[6:], [0, 0, 1525])])

    sol = solve_ivp(f, (0, 25), np.zeros(12), rtol=1e-8, atol=1e-10)
    u_end = sol.y[6, -1]
    assert u_end == pytest.approx(2.5, abs=0.1)  # the published "2.5 m/s at 1525 rpm"
    # the remaining linear damping exp(-3U) M11/20 U shifts the balance by well under a mm/s
    assert u_end == pytest.approx(u_balance, abs=2e-3)
    # the propeller's roll moment (1/10 of rho D^5 KQ n^2) heels the vehicle until the CG, 2 cm below O,
    # balances it: z_g W sin(phi) = K
    kq = 0.0700 + (0.0312 - 0.0700) / 0.6632 * 0.944 * u_end / (0.14 * n)
    roll_moment = 1026 * 0.14**5 * kq * n * n / 10
    assert math.sin(sol.y[3, -1]) == pytest.approx(roll_moment / (0.02 * model.weight), rel=1e-5)
    assert abs(sol.y[8, -1]) < 1e-6 and abs(sol.y[7, -1]) < 1e-3  # no heave, little sway


def test_full_current_axes_equal_yaw_axes_in_level_flight_and_differ_when_pitched():
    yaw, full = remus100(), remus100(current_axes="full")
    rng = np.random.default_rng(9)
    eta, nu, controls, current = random_state(rng)
    level = eta.copy()
    level[3:5] = 0
    nu_level = nu.copy()
    nu_level[3:5] = 0  # with p = q = 0 the exact current derivative is the published (r v_c, -r u_c, 0)
    assert np.allclose(yaw.acceleration(level, nu_level, controls, current),
                       full.acceleration(level, nu_level, controls, current), rtol=1e-12, atol=1e-12)
    pitched = level.copy()
    pitched[4] = 0.5
    assert not np.allclose(yaw.acceleration(pitched, nu, controls, current),
                           full.acceleration(pitched, nu, controls, current))


def test_full_current_axes_relative_motion_is_independent_of_a_constant_current():
    # With nu_c = J1^T v_c exact, the motion relative to the water does not depend on a constant current:
    # nu_r evolves as in still water. (Not with the propeller turning: the published advance speed is the
    # vehicle's speed over ground, not through the water, so n = 0 here.)
    model = remus100(current_axes="full")
    vc = np.array([0.4, -0.3, 0.1])
    eta0 = np.array([0, 0, 5, 0.2, -0.3, 0.7])
    nu_r0 = np.array([1.5, 0.1, 0.05, 0.1, -0.05, 0.2])
    from auvtrack.kinematics.rotations import j1

    def f(t, x, current):
        return np.concatenate([_eta_dot(x[:6], x[6:]), model.acceleration(x[:6], x[6:], [0.1, -0.05, 0.0], current)])

    nu0 = nu_r0.copy()
    nu0[:3] += j1(eta0[3:]).T @ vc
    moving = solve_ivp(f, (0, 5), np.concatenate([eta0, nu0]), args=(vc,), rtol=1e-8, atol=1e-10)
    still = solve_ivp(f, (0, 5), np.concatenate([eta0, nu_r0]), args=(None,), rtol=1e-8, atol=1e-10)
    x = moving.y[:, -1]
    nu_r_end = x[6:].copy()
    nu_r_end[:3] -= j1(x[3:6]).T @ vc
    assert np.allclose(nu_r_end, still.y[6:, -1], atol=1e-6)
    # the relative path is the still-water path carried by the current
    assert np.allclose(x[:3] - 5 * vc, still.y[:3, -1], atol=1e-5)


def test_actuator_lags():
    model = remus100()
    rates = model.actuator_rates([0.1, -0.1, 500.0], [0.2, 1.0, 1525.0])
    assert np.allclose(rates, [(0.2 - 0.1) / 0.1, (np.radians(15) + 0.1) / 0.1, (1525 - 500) / 1.0])
    # exact response of the lag from inside the limits: never leaves them
    sol = solve_ivp(lambda t, x: model.actuator_rates(x, [1.0, -1.0, 4000.0]), (0, 5), [0.0, 0.0, 0.0],
                    rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(0, 5, 50)
    x = sol.sol(t)
    assert np.all(np.abs(x) <= model.limits[:, None] * (1 + 1e-9))
    assert np.allclose(x[0], np.radians(15) * (1 - np.exp(-t / 0.1)), atol=1e-8)
    assert np.allclose(x[2], 1525 * (1 - np.exp(-t / 1.0)), atol=1e-6)


@pytest.mark.parametrize("key, value", [("current_axes", "body"), ("fin_limit", 0.0), ("rpm_limit", -1.0),
                                        ("fin_time_constant", float("nan")), ("fin_limit", 2.0)])
def test_constructor_refuses_bad_settings(key, value):
    with pytest.raises(ConfigError) as err:
        Remus100(**{key: value})
    assert err.value.key == key


@pytest.mark.parametrize("axes", ["yaw", "full"])
def test_current_rate_is_the_time_derivative_of_the_body_axis_current(axes):
    # Along a motion eta(t) (eta_dot = J(eta) nu) in a current v_c(t), the model's nu_c1_dot is d/dt of its
    # nu_c1; for the heading-only rotation of the published model that holds when p = q = 0 (then r = psi_dot).
    from auvtrack.kinematics.rotations import jacobian
    model, rng = remus100(current_axes=axes), np.random.default_rng(13)
    for _ in range(20):
        eta, nu, _, _ = random_state(rng)
        if axes == "yaw":
            eta[3:5] = 0.0
            nu[3:5] = 0.0
        v0, a0 = rng.normal(size=3), rng.normal(size=3)
        h, eta_dot = 1e-6, jacobian(eta[3:]) @ nu
        ahead = model.current_velocity(eta + h * eta_dot, nu, v0 + h * a0)[0]
        behind = model.current_velocity(eta - h * eta_dot, nu, v0 - h * a0)[0]
        _, rate = model.current_velocity(eta, nu, v0, a0)
        assert np.allclose(rate, (ahead - behind) / (2 * h), rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("argument, value", [("eta", [0.0] * 5), ("nu", [0.0] * 6 + [1.0]), ("controls", [0.0, 0.0]),
                                             ("controls", [0.0, 0.0, float("nan")]), ("current", [0.1, 0.2]),
                                             ("current_rate", [0.0, float("inf"), 0.0]), ("eta", "abcdef")])
def test_accelerations_refuse_a_wrong_shape_or_a_non_finite_value_naming_the_argument(argument, value):
    args = {"eta": [0.0] * 6, "nu": [1.0, 0, 0, 0, 0, 0], "controls": [0.0, 0.0, 1000.0], "current": [0.1, 0.0, 0.0],
            "current_rate": [0.0, 0.0, 0.0]}
    args[argument] = value
    with pytest.raises(ValueError, match=rf"^{argument}: expected \d finite numbers"):
        remus100().acceleration(**args)
