"""The panels of a setpoint run: each controlled output against its reference model and its setpoint.

A setpoint controller (``controller.type = "depth-heading"``) has no reference
path for E; what it tracks are its reference models, ``z_d(t)`` and
``psi_d(t)``, which lead the vehicle from where it starts to the setpoints,
and the pitch ``theta_d`` its depth loop asks of its pitch loop. These panels
draw depth, heading and pitch with those references (the columns ``ze_ref``,
``psi_ref``, ``theta_ref``) and the setpoints as levels. ``depth_heading.png``
(:mod:`auvtrack.views.plotting`) and the report draw them.
"""

from __future__ import annotations

import numpy as np

from auvtrack.results.result import Result
from auvtrack.views.panels import COLORS, Level, Panel, Series

__all__ = ["setpoint_panels"]


def setpoint_panels(result: Result) -> list[Panel]:
    """Depth, heading and pitch against their references; the setpoints as levels."""
    ctl = result.settings["controller"]
    t = result.t
    psi = np.degrees(np.unwrap(result["psi"]))
    psi_d = psi + np.degrees(result["psi_ref"] - result["psi"])
    return [
        Panel("setpoint-depth", f"depth z and its reference model z_d (setpoint {ctl['depth_m']:g} m)", "depth z (m)",
              [Series("z", t, result["z"], COLORS["z"], 1.6), Series("z_d", t, result["ze_ref"], "black", 1.1, True)],
              levels=[Level(float(ctl["depth_m"]), f"setpoint {ctl['depth_m']:g} m")]),
        Panel("setpoint-heading", f"heading ψ and its reference model ψ_d (setpoint {ctl['heading_deg']:g} deg)",
              "heading ψ (deg)", [Series("ψ", t, psi, COLORS["psi"], 1.6),
                                  Series("ψ_d", t, psi_d, "black", 1.1, True)],
              levels=[Level(float(ctl["heading_deg"]), f"setpoint {ctl['heading_deg']:g} deg")]),
        Panel("setpoint-pitch", "pitch θ and the θ_d the depth loop asks of the pitch loop", "pitch θ (deg)",
              [Series("θ", t, np.degrees(result["theta"]), COLORS["theta"], 1.6),
               Series("θ_d", t, np.degrees(result["theta_ref"]), "black", 1.1, True)]),
    ]
