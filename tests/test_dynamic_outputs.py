"""A dynamic run through the command: its own pictures are written, and `plot` reads the saved run back."""

import csv
import json

import numpy as np

from clitools import cli


def test_dynamic_run_writes_and_replots_its_pictures(tmp_path):
    out = tmp_path / "run"
    done = cli("run", "exercise3-dynamic", "--t-final", "4", "--no-video", "--out", out)
    assert done.returncode == 0, done.stderr
    for name in ("thrusters.png", "velocity_tracking.png", "transient.csv"):
        assert (out / name).stat().st_size > 0
    with open(out / "trajectory.csv", newline="") as fh:
        header = next(csv.reader(fh))
    thrusters = [c for c in header if c.startswith("thrust_")]
    assert len(thrusters) == 4 and "u_cmd" in header and "saturated" in header
    before = {n: (out / n).read_bytes() for n in ("errors.png", "thrusters.png", "velocity_tracking.png")}
    for name in before:  # spoil them: plot must write them again, the same as the run did
        (out / name).write_bytes(b"")
    again = cli("plot", out)
    assert again.returncode == 0, again.stderr
    assert {n: (out / n).read_bytes() for n in before} == before
    summary = json.loads((out / "summary.json").read_text())
    fractions = summary["thrust"]["peak_fraction_of_limit"]
    data = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    peak = max(np.abs(data[n]).max() for n in thrusters)
    assert max(fractions.values()) * 25.0 >= peak * 0.999  # 25 N is the Figure 6 AUV's forward limit

    # A column that no run of auvtrack writes: not a saved run, said in one line.
    text = (out / "trajectory.csv").read_text().splitlines()
    text[0] += ",bogus"
    text[1:] = [row + ",0" for row in text[1:]]
    (out / "trajectory.csv").write_text("\n".join(text) + "\n")
    refused = cli("plot", out)
    assert refused.returncode == 2 and "trajectory.csv" in refused.stderr
    assert len(refused.stderr.strip().splitlines()) == 1


def test_the_velocity_panels_of_a_dynamic_run_draw_v_adr_not_the_achieved_velocities():
    import tomllib

    import auvtrack
    from auvtrack.scenario.reader import builtin_text, from_document
    from auvtrack.views.panels import velocity_panels

    document = tomllib.loads(builtin_text("exercise3-dynamic"))
    document["initial"]["velocity"] = [0.0] * 6  # from rest: the velocities lag V_adr at first
    result = auvtrack.simulate(from_document(document, "from-rest").with_simulation(t_final=2.0))
    assert np.abs(result["u"] - result["u_cmd"]).max() > 1e-3
    drawn = {s.label: s for p in velocity_panels(result) if p.key.startswith("velocity-") for s in p.series}
    assert set(drawn) == {"u", "q", "r"}
    for name, series in drawn.items():
        np.testing.assert_array_equal(series.y, result[f"{name}_cmd"])


def test_the_kinematic_closed_form_is_drawn_for_kinematic_runs_only():
    import auvtrack
    from auvtrack.views.panels import error_panels

    def curves(name):
        result = auvtrack.simulate(auvtrack.load(name).with_simulation(t_final=2.0))
        return [s.label for p in error_panels(result) if p.key == "convergence" for s in p.series]

    assert any(label.startswith("e0 exp(") for label in curves("exercise1"))
    assert not any(label.startswith("e0 exp(") for label in curves("remus100-helix"))
