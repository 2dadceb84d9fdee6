"""Fossen's REMUS 100 depth and heading autopilots: the published discrete law step for step, its
continuous-time form, sample-and-hold, and the default run (30 m, 50 deg) by forward Euler and adaptively."""

import math

import numpy as np
import pytest

from auvtrack.autopilots.depth_heading import DepthHeadingAutopilot, DepthHeadingGains, ssa
from auvtrack.errors import ConfigError
from auvtrack.vehicles.remus.runs import adaptive_run, euler_run, published_setup

H = 0.02


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class PublishedAutopilot:
    """Written from the equations of depthHeadingAutopilot / integralSMC / refModel3 (Fossen 2021 eq. 16.479)."""

    def __init__(self, z_ref, psi_ref, n):
        self.z_ref, self.psi_ref, self.n = z_ref, psi_ref, n
        self.z_d = self.z_int = self.theta_int = 0.0
        self.psi_d = self.r_d = self.a_d = self.e_int = 0.0

    def __call__(self, eta, nu):
        z, theta, psi, w, q, r = eta[2], eta[4], eta[5], nu[2], nu[4], nu[5]
        # depth: low-pass reference, PI outer loop -> theta_d, PID pitch loop with w feedback
        self.z_d = math.exp(-H * 0.02) * self.z_d + (1 - math.exp(-H * 0.02)) * self.z_ref
        theta_d = 0.1 * ((z - self.z_d) + self.z_int / 100.0)
        ds = -5.0 * wrap(theta - theta_d) - 2.0 * q - 0.3 * self.theta_int - 5.0 * w
        self.z_int += H * (z - self.z_d)
        self.theta_int += H * wrap(theta - theta_d)
        # heading: integral SMC on the Nomoto model K = 0.25, T = 1
        lam, e_x, e_v = 0.1, psi - self.psi_d, r - self.r_d
        vr_dot = self.a_d - 2 * lam * e_v - lam**2 * wrap(e_x)
        vr = self.r_d - 2 * lam * wrap(e_x) - lam**2 * self.e_int
        sigma = e_v + 2 * lam * wrap(e_x) + lam**2 * self.e_int
        sat = math.copysign(1.0, sigma) if abs(sigma / 0.1) > 1 else sigma / 0.1
        dr = (1.0 * vr_dot + vr - 0.5 * sigma - 0.05 * sat) / 0.25
        self.e_int += H * wrap(e_x)
        # third-order reference model, wn 0.1, zeta 1, |r_d| <= 5 deg/s
        jerk = 0.1**3 * (self.psi_ref - self.psi_d) - 3 * 0.1**2 * self.r_d - 3 * 0.1 * self.a_d
        self.psi_d += H * self.r_d
        self.r_d += H * self.a_d
        self.a_d += H * jerk
        self.r_d = max(-math.radians(5), min(math.radians(5), self.r_d))
        return [dr, -ds, self.n]


def test_ssa_is_the_smallest_signed_angle():
    for a in np.linspace(-20, 20, 81):
        assert -math.pi <= ssa(a) < math.pi
        assert math.isclose(math.cos(ssa(a)), math.cos(a), abs_tol=1e-12)
        assert math.isclose(math.sin(ssa(a)), math.sin(a), abs_tol=1e-12)


def test_discrete_autopilot_is_the_published_law_step_for_step():
    rng = np.random.default_rng(2)
    ours = DepthHeadingAutopilot(30.0, 6.0, 1525.0)
    theirs = PublishedAutopilot(30.0, 6.0, 1525.0)
    eta, nu, r_d_max = np.zeros(6), np.zeros(6), 0.0
    for _ in range(2000):  # a random walk of states over 40 s, through the rate limit and the boundary layer
        eta = eta + rng.normal(scale=[0.5, 0.5, 0.3, 0.01, 0.02, 0.05])
        nu = 0.9 * nu + rng.normal(scale=[0.1, 0.05, 0.05, 0.02, 0.02, 0.02])
        assert np.allclose(ours.step(eta, nu), theirs(eta, nu), rtol=1e-12, atol=1e-12)
        r_d_max = max(r_d_max, abs(theirs.r_d))
    assert r_d_max == pytest.approx(math.radians(5))  # the reference did reach its rate limit


def test_discrete_autopilot_is_forward_euler_of_the_continuous_one():
    ap = DepthHeadingAutopilot(20.0, 1.0, 1000.0)
    rng = np.random.default_rng(4)
    for _ in range(50):
        s = rng.normal(scale=[10, 5, 0.5, 0.5, 1.0, 0.03, 0.01], size=7)
        eta, nu = rng.normal(size=6), rng.normal(scale=0.3, size=6)
        ap.state = s.copy()
        out = ap.step(eta, nu)
        # the depth filter is taken exactly; from the filtered state the rest is one Euler step
        s_f = s.copy()
        s_f[0] = math.exp(-H * 0.02) * s[0] + (1 - math.exp(-H * 0.02)) * 20.0
        controls, rates = ap.continuous(eta, nu, s_f)
        assert np.allclose(out, controls, rtol=1e-12, atol=1e-12)
        assert ap.state[0] == pytest.approx(s_f[0], rel=1e-14)
        want = s_f + H * rates
        want[5] = np.clip(s[5] + H * s[6], -math.radians(5), math.radians(5))
        assert np.allclose(ap.state[1:], want[1:], rtol=1e-12, atol=1e-14)
        # and the filter's rate is the continuous one to first order
        assert rates[0] == pytest.approx((s_f[0] - s[0]) / H, rel=1e-3)


def test_reference_yaw_rate_stops_at_its_limit_in_continuous_time():
    ap = DepthHeadingAutopilot(0.0, 3.0, 0.0)
    r_max = math.radians(5)
    _, rates = ap.continuous(np.zeros(6), np.zeros(6), [0, 0, 0, 0, 0, r_max, 0.01])
    assert rates[5] == 0.0 and rates[4] == r_max
    _, rates = ap.continuous(np.zeros(6), np.zeros(6), [0, 0, 0, 0, 0, r_max, -0.01])
    assert rates[5] == -0.01


def test_sampled_call_holds_between_samples():
    ap = DepthHeadingAutopilot(30.0, 1.0, 1525.0)
    eta, nu = np.zeros(6), np.array([1.0, 0, 0, 0, 0, 0])
    first = ap(0.0, eta, nu)
    moved = eta + np.array([0, 0, 1.0, 0, 0.1, 0.3])
    assert np.array_equal(ap(0.013, moved, nu), first)          # within the period: held
    ref = DepthHeadingAutopilot(30.0, 1.0, 1525.0)
    ref.step(eta, nu)
    assert np.array_equal(ap(0.02, moved, nu), ref.step(moved, nu))  # the next sample at k h
    assert np.array_equal(ap(0.03, eta, nu), ap(0.02, eta, nu))


@pytest.mark.parametrize("kwargs, key", [(dict(depth=-1.0), "depth"), (dict(depth=150.0), "depth"),
                                         (dict(rpm=2000.0), "rpm"), (dict(heading=float("nan")), "heading"),
                                         (dict(sample_time=0.0), "sample_time")])
def test_autopilot_refuses_bad_settings(kwargs, key):
    args = dict(depth=30.0, heading=0.5, rpm=1525.0) | kwargs
    with pytest.raises(ConfigError) as err:
        DepthHeadingAutopilot(args.pop("depth"), args.pop("heading"), args.pop("rpm"), **args)
    assert err.value.key == key
    with pytest.raises(ConfigError) as err:
        DepthHeadingGains(lam=-0.1)
    assert err.value.key == "controller.gains.lam"  # the file's key, as a file's gains say it


def test_default_run_reaches_depth_and_heading_and_both_integrations_agree():
    model, autopilot, current, t_final = published_setup()
    euler = euler_run(model, autopilot, current, t_final)
    adaptive = adaptive_run(model, autopilot, current, t_final, rtol=1e-6, method="LSODA")
    for run in (euler, adaptive):
        assert run.t[-1] == pytest.approx(200.0)
        assert run.eta[-1, 2] == pytest.approx(30.0, abs=0.5)               # depth 30 m (still closing in)
        assert math.degrees(run.eta[-1, 5]) == pytest.approx(50.0, abs=0.1)  # heading 50 deg
        assert run.nu[-1, 0] == pytest.approx(2.4, abs=0.1)                # 1525 rpm: about 2.4 m/s, pitched
        assert np.all(np.abs(run.actuators) <= model.limits * (1 + 1e-12))
    # Euler at 50 Hz and the adaptive run differ by the O(h) of Fossen's discretisation only
    at = np.searchsorted(euler.t, adaptive.t)
    assert np.abs(euler.eta[at, :3] - adaptive.eta[:, :3]).max() < 0.3
    assert np.abs(euler.eta[at, 3:] - adaptive.eta[:, 3:]).max() < 0.01
