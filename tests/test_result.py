"""A Result describes its own signals, pickles, and round-trips through CSV and pandas."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from auvtrack.results.result import Result
from auvtrack.signals import KNOWN, Signal, describe, format_metric, ordered


@pytest.fixture(scope="module")
def run(run_scenario):
    return run_scenario("exercise3", t_final=4.0)


def test_signals_describe_every_column_with_unit_and_frame(run):
    assert run.names == tuple(s.name for s in KNOWN) == tuple(run.data)
    units = {s.name: s.unit for s in run.signals}
    frames = {s.name: s.frame for s in run.signals}
    assert units["t"] == "s" and units["xe"] == "m" and units["psi"] == "rad" and units["q"] == "rad/s"
    assert units["u_c"] == "m/s" and units["err_theta"] == "rad"
    assert frames["xe_ref"] == "inertial" and frames["u"] == "body" and frames["w_c"] == "body"
    assert run.signal("err_x").description.startswith("tracking error")


def test_pickle_round_trip_keeps_every_number(run):
    back = pickle.loads(pickle.dumps(run))
    assert back == run and back is not run
    assert back.dense is None and run.dense is not None
    # Without the dense output, at() interpolates the samples: exact at the sample times.
    np.testing.assert_array_equal(back.at(run.t[3:6])["xe"], run["xe"][3:6])


def test_equality_sees_one_changed_number(run):
    back = pickle.loads(pickle.dumps(run))
    back.data["ye"] = back.data["ye"].copy()
    back.data["ye"][7] += 1e-15
    assert back != run


def test_csv_round_trip_is_bit_for_bit(run, tmp_path):
    run.to_csv(tmp_path / "trajectory.csv")
    back = Result.from_csv(tmp_path / "trajectory.csv", controlled=run.controlled)
    assert back.names == run.names and back.signals == run.signals
    for name in run.names:
        np.testing.assert_array_equal(back[name], run[name], err_msg=name)
    assert back.metrics() == run.metrics()


def test_to_pandas_has_the_columns_and_units(run):
    df = run.to_pandas()
    assert list(df.columns) == list(run.names) and len(df) == run.t.size
    np.testing.assert_array_equal(df["err_y"].to_numpy(), run["err_y"])
    assert df.attrs["units"]["r"] == "rad/s" and df.attrs["frames"]["x"] == "inertial"


def test_extra_signals_travel_with_the_result(tmp_path):
    thrust = Signal("f_1", "N", "body", "force of thruster 1")
    res = Result("toy", {"t": np.arange(3.0), "x": np.ones(3), "f_1": np.array([1.0, 2.5, -3.0])}, ("x",),
                 signals=(describe("t"), describe("x"), thrust))
    back = pickle.loads(pickle.dumps(res))
    assert back.signal("f_1").unit == "N"
    res.to_csv(tmp_path / "toy.csv")
    assert (tmp_path / "toy.csv").read_text().splitlines()[0] == "t,x,f_1"
    np.testing.assert_array_equal(Result.from_csv(tmp_path / "toy.csv")["f_1"], [1.0, 2.5, -3.0])
    with pytest.raises(ValueError, match="signals without data: f_2"):
        Result("toy", {"t": np.arange(3.0)}, (), signals=(describe("t"), Signal("f_2", "N", "body", "")))


def test_ordered_puts_known_signals_in_column_order_and_others_after():
    assert ordered(["err_x", "zz", "t", "x", "aa"]) == ["t", "x", "err_x", "zz", "aa"]


def test_metric_lines_are_formatted_in_one_place():
    line = format_metric("position_error_m", {"components": ["x", "y"], "final": 1.23456e-9,
                                              "max_last_90pct": 2e-3})
    assert line == "position error of E (x, y): final 1.23e-09 m, max over the last 90 %: 0.002 m"
    assert format_metric("psi_error_rad", {"final": 0.5, "max_last_90pct": 1.0}).startswith("psi error: final 0.5 rad")


def test_time_saturated_is_the_time_the_flag_holds_never_more_than_the_run(run):
    # exercise3 for 4 s, sampled every 0.1 s. Each flagged sample holds until the next; the last starts nothing.
    n = run.t.size
    assert run.time_where(np.ones(n, bool)) == pytest.approx(run.t[-1] - run.t[0])
    assert run.time_where(np.zeros(n, bool)) == 0.0
    first_half = run.t < run.t[-1] / 2
    assert run.time_where(first_half) == pytest.approx(run.t[np.count_nonzero(first_half)] - run.t[0])


def test_at_evaluates_the_closed_loop_once_per_time_grid_and_hands_out_copies():
    """The pictures, the report and transient.csv ask for the same fine samples: at() keeps its answer."""
    calls = []

    def dense(times):
        calls.append(times.copy())
        return {"t": times.copy(), "x": times**2}

    t = np.linspace(0.0, 2.0, 5)
    result = Result("memo", {"t": t, "x": t**2}, ("x",), dense=dense)
    grid = np.linspace(0.0, 2.0, 7)
    first = result.at(grid)
    first["x"][:] = -1.0  # a caller's change stays its own
    again = result.at(grid.copy())
    assert len(calls) == 1 and np.array_equal(again["x"], grid**2)
    result.at(np.linspace(0.0, 1.0, 7))
    assert len(calls) == 2
    assert "_at_memo" not in pickle.loads(pickle.dumps(result)).__dict__
