"""Wave spectra: zeroth moment hs^2/16, peak at 2 pi / tp, higher moments in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from auvtrack.errors import ConfigError
from auvtrack.ocean.spectra import Jonswap, PiersonMoskowitz, make_spectrum

CASES = [(2.0, 8.0), (0.5, 4.0), (6.0, 14.0)]


def m0_by_quad(spectrum) -> float:
    """Independent of Spectrum.moment: quad over [0, w_p] and [w_p, inf)."""
    wp = 2 * math.pi / spectrum.tp
    f = lambda w: float(spectrum.density(w))  # noqa: E731
    return quad(f, 0.0, wp, limit=200)[0] + quad(f, wp, math.inf, limit=200)[0]


@pytest.mark.parametrize(("hs", "tp"), CASES)
def test_pierson_moskowitz_m0_and_peak(hs, tp):
    s = PiersonMoskowitz(hs, tp)
    assert m0_by_quad(s) == pytest.approx(hs**2 / 16, rel=1e-6)
    assert s.moment(0) == pytest.approx(hs**2 / 16, rel=1e-9)
    wp = 2 * math.pi / tp
    peak = minimize_scalar(
        lambda w: -float(s.density(w)), bounds=(0.5 * wp, 2 * wp), method="bounded", options={"xatol": 1e-10}
    ).x
    assert peak == pytest.approx(wp, rel=1e-4)
    # d/dw of the PM density vanishes where w^4 = w_p^4 (the analytic mode)
    assert s.peak_frequency == pytest.approx(wp, rel=1e-15)


@pytest.mark.parametrize(("hs", "tp"), CASES)
def test_pierson_moskowitz_higher_moments_in_closed_form(hs, tp):
    """m_n = (A/4) B^((n-4)/4) Gamma((4-n)/4), A = 5/16 hs^2 w_p^4, B = 5/4 w_p^4; Tz = 2 pi sqrt(m0/m2)."""
    s = PiersonMoskowitz(hs, tp)
    wp = 2 * math.pi / tp
    a, b = 5 / 16 * hs**2 * wp**4, 1.25 * wp**4
    for n in (1, 2):
        exact = a / 4 * b ** ((n - 4) / 4) * math.gamma((4 - n) / 4)
        assert s.moment(n) == pytest.approx(exact, rel=1e-8)
    assert 2 * math.pi * math.sqrt(s.moment(0) / s.moment(2)) == pytest.approx(0.710 * tp, rel=1e-3)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
@pytest.mark.parametrize(("hs", "tp"), CASES)
def test_jonswap_m0_and_peak(hs, tp, gamma):
    exact = Jonswap(hs, tp, gamma)
    dnv = Jonswap(hs, tp, gamma, normalise="dnv")
    assert m0_by_quad(exact) == pytest.approx(hs**2 / 16, rel=1e-6)  # renormalised: m0 exact
    assert m0_by_quad(dnv) == pytest.approx(hs**2 / 16, rel=0.02)  # DNV's A_gamma: within 2 % (1.8 % at 7)
    assert dnv.scale == pytest.approx(1 - 0.287 * math.log(gamma), rel=1e-15)
    wp = 2 * math.pi / tp
    peak = minimize_scalar(
        lambda w: -float(exact.density(w)), bounds=(0.7 * wp, 1.3 * wp), method="bounded", options={"xatol": 1e-10}
    ).x
    assert peak == pytest.approx(wp, rel=1e-4)


def test_jonswap_with_gamma_one_is_pierson_moskowitz():
    w = np.linspace(0.05, 5.0, 500)
    np.testing.assert_allclose(
        Jonswap(2.0, 8.0, 1.0, normalise="dnv").density(w), PiersonMoskowitz(2.0, 8.0).density(w), rtol=1e-14
    )


def test_density_shapes_and_zero_frequency():
    s = make_spectrum("jonswap", 2.0, 8.0, 3.3)
    assert s.density(0.0) == 0.0 and s.density(-1.0) == 0.0
    assert s.density(np.zeros((2, 3))).shape == (2, 3)
    assert isinstance(s.density(0.7), np.ndarray)
    assert make_spectrum("pierson-moskowitz", 2.0, 8.0).describe() == {
        "spectrum": "pierson-moskowitz",
        "hs": 2.0,
        "tp": 8.0,
    }


@pytest.mark.parametrize(
    ("args", "key"),
    [
        (("jonswap", 0.0, 8.0), "waves.hs"),
        (("jonswap", 2.0, float("nan")), "waves.tp"),
        (("jonswap", 2.0, -8.0), "waves.tp"),
        (("jonswap", 2.0, 8.0, 0.5), "waves.gamma"),
        (("jonswap", 2.0, 8.0, 9.0), "waves.gamma"),
        (("pierson-moskowitz", 2.0, 8.0, 3.3), "waves.gamma"),
        (("bretschneider", 2.0, 8.0), "waves.spectrum"),
        (("jonswap", 31.0, 20.0), "waves.hs"),  # above the highest sea states
        (("jonswap", 2.0, 31.0), "waves.tp"),  # longer than any swell
        (("jonswap", 2.0, 2.9), "waves.tp"),  # hs / lambda_p = 2 / (9.81 2.9^2 / 2 pi) = 0.153 > 1/7: breaking
        (("pierson-moskowitz", 2.0, 0.01), "waves.tp"),
    ],
)
def test_bad_settings_are_refused(args, key):
    with pytest.raises(ConfigError) as err:
        make_spectrum(*args)
    assert err.value.key == key


def test_unknown_normalisation_is_refused():
    with pytest.raises(ConfigError) as err:
        Jonswap(2.0, 8.0, normalise="ittc")
    assert err.value.key == "waves.normalise"


def test_the_steepest_sea_accepted_is_one_seventh():
    """hs / (g tp^2 / 2 pi) = 1/7 exactly at tp = sqrt(14 pi hs / g): accepted there, refused just below."""
    tp = math.sqrt(14.0 * math.pi * 2.0 / 9.81)
    assert Jonswap(2.0, tp * (1 + 1e-9)).tp == tp * (1 + 1e-9)
    with pytest.raises(ConfigError) as err:
        Jonswap(2.0, tp * (1 - 1e-6))
    assert err.value.key == "waves.tp" and f"tp >= {tp:.3g} s" in err.value.message
