"""``ocean.png``: the water a run met, for a run in a non-constant ocean (:mod:`auvtrack.ocean`).

Panels, each only when the run has what it shows:

* the water's velocity at O against time (``vc_n, vc_e, vc_d``, inertial NED, m/s) and its speed;
* a depth profile (``current.kind = "profile"``, alone or in a sum): its components against depth, the
  depths the vehicle visited marked on it;
* the waves' spectrum S(w) (m^2 s) with the periodogram of the realisation at a fixed point (a record of
  the same sea state, rebuilt from the summary's settings with its seed), the peak frequency marked;
* the elevation of the surface above O (``eta_w``, m) and the vehicle's depth.

Everything is rebuilt from the columns and ``settings.current_inertial`` (the summary's description of
the water), so a saved run draws it again (``auvtrack plot``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from auvtrack.results.result import Result
from auvtrack.views.panel_types import literal

__all__ = ["ocean_figure", "has_ocean", "ocean_parts", "rebuild_sea", "welch"]

_COLORS = {"vc_n": "#1f77b4", "vc_e": "#ff7f0e", "vc_d": "#2ca02c"}


def has_ocean(result: Result) -> bool:
    """True for a run that wrote the water at O (a non-constant ocean)."""
    return "vc_n" in result.data


def ocean_parts(description: Any, kind: str) -> list[dict]:
    """The parts of ``kind`` ("profile", "waves") in a summary's description of the water (nested sums)."""
    if not isinstance(description, dict):
        return []
    if description.get("kind") == kind:
        return [description]
    return [p for part in description.get("parts", []) or [] for p in ocean_parts(part, kind)]


def rebuild_sea(part: dict):
    """The :class:`~auvtrack.ocean.waves.SeaState` a summary describes (same spectrum, components, seed)."""
    from auvtrack.ocean.spectra import make_spectrum
    from auvtrack.ocean.waves import SeaState

    spectrum = make_spectrum(part["spectrum"], part["hs"], part["tp"], part.get("gamma"),
                             part.get("normalise", "exact"))
    return SeaState(spectrum, int(part["components"]), float(part.get("direction", 0.0)), part.get("spreading"),
                    int(part["seed"]), tail=float(part.get("tail", 1e-3)))


def _current_panel(ax, result: Result) -> None:
    t = result.t
    for name, label in (("vc_n", "north"), ("vc_e", "east"), ("vc_d", "down")):
        ax.plot(t, result[name], color=_COLORS[name], lw=1.0, label=label)
    speed = np.linalg.norm(result.columns(["vc_n", "vc_e", "vc_d"]), axis=1)
    ax.plot(t, speed, color="black", lw=1.4, label="speed")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("m/s")
    ax.set_title("water velocity at the vehicle (O), NED", fontsize=10, loc="left")
    ax.legend(fontsize=8, ncol=4, loc="lower right", bbox_to_anchor=(1.0, 1.0), frameon=False)  # above the axes
    ax.grid(alpha=0.3)


def _profile_panel(ax, result: Result, part: dict) -> None:
    from auvtrack.ocean.profile import DepthProfile

    profile = DepthProfile(part["depths"], part["velocities"], ends=part.get("ends", "pchip"))
    z = result["z"]
    lo = min(float(np.min(profile.depths)), float(z.min()))
    hi = max(float(np.max(profile.depths)), float(z.max()))
    grid = np.linspace(lo - 0.05 * (hi - lo + 1), hi + 0.05 * (hi - lo + 1), 300)
    v = np.array([profile.velocity(0.0, (0.0, 0.0, zk)) for zk in grid])
    for k, (name, label) in enumerate((("vc_n", "north"), ("vc_e", "east"), ("vc_d", "down"))):
        if np.ptp(v[:, k]) > 0 or np.any(v[:, k] != 0):
            ax.plot(v[:, k], grid, color=_COLORS[name], lw=1.3, label=label)
            ax.plot(profile.velocities[:, k], profile.depths, "o", color=_COLORS[name], ms=4)
    speed = np.linalg.norm(v, axis=1)
    ax.plot(speed, grid, color="black", lw=1.4, label="speed")
    ax.axhspan(float(z.min()), float(z.max()), color="tab:purple", alpha=0.12,
               label=f"vehicle: {z.min():.3g} to {z.max():.3g} m")
    visited = np.linalg.norm([profile.velocity(0.0, (0.0, 0.0, zk)) for zk in z[:: max(1, len(z) // 60)]], axis=1)
    ax.plot(visited, z[:: max(1, len(z) // 60)], "|", color="tab:purple", ms=8)
    ax.set_ylim(grid[-1], grid[0])  # depth grows downwards
    ax.set_xlabel("m/s (inertial NED)")
    ax.set_ylabel("depth z (m)")
    ax.set_title("current profile (nodes dotted), the vehicle's depths", fontsize=10, loc="left")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)


def welch(x: np.ndarray, fs: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """One-sided power spectral density of ``x`` (unit^2 / Hz) at frequencies f (Hz): Welch's average of Hann-
    windowed periodograms of ``n`` samples overlapping by half (sampling rate ``fs``, Hz)."""
    win = np.hanning(n)
    starts = range(0, len(x) - n + 1, n // 2)
    power = np.mean([np.abs(np.fft.rfft((x[i:i + n] - x[i:i + n].mean()) * win)) ** 2 for i in starts], axis=0)
    power /= fs * np.sum(win * win)
    power[1:(-1 if n % 2 == 0 else None)] *= 2.0  # one-sided: all but zero (and Nyquist) count twice
    return np.fft.rfftfreq(n, 1.0 / fs), power


def _spectrum_panel(ax, part: dict) -> None:
    sea = rebuild_sea(part)
    wp = sea.spectrum.peak_frequency
    dt = 0.25 * 2 * math.pi / float(sea.w.max())
    n = 2 ** 15
    record = sea.elevation(np.arange(n) * dt)
    f, pxx = welch(record, 1.0 / dt, 4096)
    w = 2 * math.pi * f
    ax.plot(w[1:], pxx[1:] / (2 * math.pi), color="#1f77b4", lw=1.0,
            label=f"periodogram of the realisation (Welch, {n * dt:.0f} s at a fixed point)")
    grid = np.linspace(0.2 * wp, min(4.0 * wp, float(w.max())), 400)
    ax.plot(grid, sea.spectrum.density(grid), color="black", lw=1.6,
            label=f"{part['spectrum']}: Hs {part['hs']:g} m, Tp {part['tp']:g} s")
    ax.axvline(wp, color="#888", ls=":", lw=1)
    ax.text(wp, ax.get_ylim()[1] * 0.95, " ω_p = 2π/Tp", fontsize=8, va="top")
    ax.set_xlim(grid[0], grid[-1])
    ax.set_xlabel("ω (rad/s)")
    ax.set_ylabel("S(ω) (m² s)")
    ax.set_title(f"wave spectrum: m0 {sea.m0:.3g} m² (Hs²/16 = {sea.spectrum.m0_nominal:.3g}), "
                 f"{sea.components} components, seed {sea.seed}", fontsize=10, loc="left")
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)


def _elevation_panel(ax, result: Result) -> None:
    t = result.t
    eta = result["eta_w"]
    ax.plot(t, eta, color="#1f77b4", lw=0.9, label=f"η_w above O (std {eta.std():.3g} m, Hs ≈ {4 * eta.std():.3g} m)")
    ax.plot(t, -result["z"], color="black", lw=1.2, label="vehicle: -z (m)")
    ax.axhline(0.0, color="#888", lw=0.8, ls=":")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("m (up)")
    ax.set_title("sea surface above the vehicle and the vehicle's height (-z)", fontsize=10, loc="left")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)


def ocean_figure(result: Result) -> Figure:
    """The water the run met: current at O, the profile, the spectrum, the elevation (module notes)."""
    settings = result.settings if isinstance(result.settings, dict) else {}
    description = settings.get("current_inertial")
    profiles = ocean_parts(description, "profile")
    seas = ocean_parts(description, "waves")
    rows = 1 + (1 if profiles or seas else 0) + (1 if seas else 0)
    fig = Figure(figsize=(11, 3.3 * rows + 0.8), dpi=100)
    grid = fig.add_gridspec(rows, 2 if profiles and seas else 1)
    _current_panel(fig.add_subplot(grid[0, :]), result)
    if profiles and seas:
        _profile_panel(fig.add_subplot(grid[1, 0]), result, profiles[0])
        _spectrum_panel(fig.add_subplot(grid[1, 1]), seas[0])
    elif profiles:
        _profile_panel(fig.add_subplot(grid[1, 0]), result, profiles[0])
    elif seas:
        _spectrum_panel(fig.add_subplot(grid[1, 0]), seas[0])
    if seas and "eta_w" in result.data:
        _elevation_panel(fig.add_subplot(grid[rows - 1, :]), result)
    kind = description.get("kind") if isinstance(description, dict) else "current"
    fig.suptitle(f"{literal(result.scenario)}: the ocean at the vehicle ({kind})", fontsize=12)
    fig.tight_layout()
    return fig
