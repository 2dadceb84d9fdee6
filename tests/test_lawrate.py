"""KinematicController.rate: V_adr_dot from the reference jets and the current rate, against differences."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auvtrack import Actuation, ConstantCurrent, KinematicController
from auvtrack.errors import ConfigError
from auvtrack.kinematics.rotations import j1, jacobian
from auvtrack.ocean.currents import ExpressionCurrent
from auvtrack.references import LookAt, Reference, Spiral, Tangent
from auvtrack.references.expressions import parse
from auvtrack.simulation.loop import ClosedLoop

MASKS = [("u q r", "x y z", (0.5, 0.0, 0.0)), ("u v w p q r", "x y z phi theta psi", (0.5, 0.1, -0.2)),
         ("u v w r", "x y z psi", (0.5, 0.0, 0.0))]
vec = lambda lo, hi: st.lists(st.floats(lo, hi), min_size=6, max_size=6).map(np.array)  # noqa: E731


def _law(masks, current=None, attitude=None):
    a = Actuation.from_names(*masks)
    gains = [1.0 + i for i in range(len(a.controlled))]
    current = current or ConstantCurrent((0.1, 0.05, 0.02))
    return KinematicController(a, gains, Reference(Spiral(), attitude or Tangent()), current)


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(MASKS), vec(-1.0, 1.0), st.floats(0.0, 60.0), vec(-0.5, 0.5), vec(-1.0, 1.0))
def test_rate_is_the_total_derivative_for_any_velocity_state(masks, eta, t, nu_r, nu_r_dot):
    """A dynamic plant's state: the actual nu_r (not the commanded one) moves the pose, and nu_r_dot[hu] enters B."""
    law = _law(masks)
    rate = law.rate(t, eta, nu_r)
    unact = list(law.actuation.unactuated)
    nu_c = np.concatenate([j1(eta[3:]).T @ law.current(t), np.zeros(3)])
    eta_dot = jacobian(eta[3:]) @ (nu_r + nu_c)
    h = 1e-6
    v_adr = lambda s: law.command(t + s, eta + s * eta_dot, nu_r + s * nu_r_dot).v_adr  # noqa: E731
    fd = (v_adr(h) - v_adr(-h)) / (2 * h)
    exact = rate.drift + rate.coupling @ nu_r_dot[unact]
    # Central differences carry round-off of about eps |V_adr| / h, spread over all components: compare
    # normwise (a wrong term would be off by O(1) relative, not 1e-6).
    assert np.linalg.norm(exact - fd) <= 1e-6 * (1.0 + np.linalg.norm(fd)), (exact, fd)
    np.testing.assert_allclose(rate.v_adr, v_adr(0.0), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("masks", MASKS, ids=lambda m: m[0])
def test_rate_along_the_kinematic_closed_loop(masks):
    """On the kinematic plant the vehicle moves with V_adr itself: d/dt V_adr(t, x(t)) by differences of the flow."""
    t0 = 1.7
    current = ExpressionCurrent([parse("0.2*sin(0.3*t)", "c"), parse("0.05 + 0.01*t", "c"), parse("0", "c")],
                                ["0.2*sin(0.3*t)", "0.05 + 0.01*t", 0])
    law = _law(masks, current, LookAt((0.3, -0.4, 1.0)))
    loop = ClosedLoop(law)
    x = np.array([0.2, -1.8, -2.9, 0.1, -0.2, 0.3])
    cmd = law.command(t0, x)
    rate = law.rate(t0, x, cmd.nu_water)
    h = 1e-6
    dx = np.asarray(loop(t0, x))
    fd = (law.command(t0 + h, x + h * dx).v_adr - law.command(t0 - h, x - h * dx).v_adr) / (2 * h)
    np.testing.assert_allclose(rate.drift, fd, rtol=1e-6, atol=1e-7)  # nu_r_dot[hu] = 0 on this plant
    assert np.max(np.abs(rate.drift)) > 1e-2  # not a trivially zero rate


def test_the_lecture_programs_law_has_no_exact_rate():
    a = Actuation.from_names("u q r", "x y z", (0.5, 0, 0))
    law = KinematicController(a, 1.0, Reference(Spiral(), LookAt()), as_printed=True)
    with pytest.raises(ConfigError, match="as_printed"):
        law.rate(0.0, np.zeros(6), np.zeros(6))
