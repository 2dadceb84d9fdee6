"""Issue 23: a saved run as a ROS 2 bag (MCAP), read back with rosbags' AnyReader and with mcap's own reader.

Judged by: every topic's values equal trajectory.csv (positions and velocities exactly, quaternions equal
to J1 of the Euler angles to 1e-12), the NED -> ENU frames by hand, one message a sample with strictly
increasing stamps, an indexed and compressed file, one-line errors and no half-written file.
"""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

import auvtrack
from auvtrack.export import mcap_writer
from auvtrack.export.mcap_writer import export_mcap
from auvtrack.export.msgdefs import DEFINITIONS, definition
from auvtrack.export.topics import HULL_DIAMETER, HULL_LENGTH, topics
from auvtrack.kinematics.rotations import j1
from auvtrack.navigation.columns import BIAS_NAMES
from auvtrack.navigation.columns import ERROR_NAMES as NAV_ERRORS
from auvtrack.results.folder import MARKER
from auvtrack.results.tables import read_csv, write_csv
from auvtrack.signals import OCEAN_NAMES
from clitools import cli

pytestmark = pytest.mark.xdist_group("export-mcap")

KINDS = {"kinematic": "exercise3", "thrusters": "exercise3-dynamic", "fins": "remus100-survey",
         "autopilot": "remus100-autopilot", "path": "remus100-alos", "navigated": "exercise3-dynamic-ins"}
NAVIGATION = {"/navigation/odom", "/navigation/errors", "/navigation/sd", "/navigation/bias", "/navigation/consistency"}
EVERY_RUN = {"/tf", "/odom", "/control_point/pose", "/reference/pose", "/current", "/errors", "/reference/path",
             "/markers", "/summary"}
ADDED = {"kinematic": set(), "thrusters": {"/thrusters", "/wrench", "/velocity_command", "/saturated"},
         "fins": {"/actuators", "/wrench", "/velocity_command", "/ground_velocity", "/saturated"},
         "autopilot": {"/actuators", "/wrench", "/ground_velocity"},
         "path": {"/actuators", "/wrench", "/ground_velocity", "/guidance", "/water"},  # remus100-alos: MSS's current
         "navigated": {"/thrusters", "/wrench", "/velocity_command", "/saturated"} | NAVIGATION}
ONCE = {"/reference/path", "/markers", "/summary"}
HUMBLE = get_typestore(Stores.ROS2_HUMBLE)


def _save(name: str, folder: Path, t_final: float) -> Path:
    result = auvtrack.simulate(auvtrack.load(name).with_simulation(t_final=t_final))
    folder.mkdir(parents=True)
    result.to_csv(folder / "trajectory.csv")
    result.to_json(folder / "summary.json")
    return folder


def _rosbags(path: Path) -> dict[str, list[tuple[int, object]]]:
    """topic -> [(log time, message)] decoded by rosbags with ROS 2 Humble's own definitions."""
    out: dict[str, list] = {}
    with AnyReader([path], default_typestore=HUMBLE) as reader:
        for connection, t, raw in reader.messages():
            out.setdefault(connection.topic, []).append((t, reader.deserialize(raw, connection.msgtype)))
    return out


def _mcap(path: Path) -> dict[str, list[tuple[int, object]]]:
    """topic -> [(log time, message)] decoded by mcap_ros2 with the definitions the file holds."""
    out: dict[str, list] = {}
    with open(path, "rb") as fh:
        for _, channel, message, decoded in make_reader(fh, decoder_factories=[DecoderFactory()]) \
                .iter_decoded_messages(log_time_order=True):
            out.setdefault(channel.topic, []).append((message.log_time, decoded))
    return out


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    """kind -> (folder, columns of trajectory.csv, bag, {reader: topic -> messages}): five short runs, exported."""
    made = {}
    for kind, name in KINDS.items():
        folder = _save(name, tmp_path_factory.mktemp(kind) / "run", 10.0 if kind == "path" else 3.0)
        bag = folder.parent / "run.mcap"
        export_mcap(folder, bag)
        made[kind] = (folder, read_csv(folder / "trajectory.csv"), bag, {"rosbags": _rosbags(bag), "mcap": _mcap(bag)})
    return made


def _vec(v) -> list[float]:
    return [v.x, v.y, v.z]


def _quat(q) -> list[float]:
    return [q.x, q.y, q.z, q.w]


def _odometry(m) -> list[float]:
    return _vec(m.pose.pose.position) + _vec(m.twist.twist.linear) + _vec(m.twist.twist.angular)


#: topic -> (columns, the values of one message in their order)
VALUES = {
    "/odom": (("x", "y", "z", "u", "v", "w", "p", "q", "r"), lambda m: _odometry(m)),
    "/control_point/pose": (("xe", "ye", "ze"), lambda m: _vec(m.pose.position)),
    "/reference/pose": (("xe_ref", "ye_ref", "ze_ref"), lambda m: _vec(m.pose.position)),
    "/current": (("u_c", "v_c", "w_c"), lambda m: _vec(m.vector)),
    "/errors": (tuple(f"err_{n}" for n in ("x", "y", "z", "phi", "theta", "psi")), lambda m: list(m.data)),
    "/wrench": (tuple(f"tau_{n}" for n in "XYZKMN"), lambda m: _vec(m.wrench.force) + _vec(m.wrench.torque)),
    "/velocity_command": (tuple(f"{n}_cmd" for n in "uvwpqr"),
                          lambda m: _vec(m.twist.linear) + _vec(m.twist.angular)),
    "/ground_velocity": (("u_g", "v_g", "w_g"), lambda m: _vec(m.vector)),
    "/water": (("vc_n", "vc_e", "vc_d"), lambda m: _vec(m.vector)),
    "/actuators": (("delta_r", "delta_s", "n_rpm", "delta_r_cmd", "delta_s_cmd", "n_rpm_cmd"), lambda m: list(m.data)),
    "/guidance": (("y_e", "z_e", "leg", "psi_d", "theta_d", "beta_hat", "alpha_hat", "beta_c", "alpha_c"),
                  lambda m: list(m.data)),
    "/saturated": (("saturated",), lambda m: [float(m.data)]),
    "/navigation/odom": (("x_hat", "y_hat", "z_hat", "u_hat", "v_hat", "w_hat", "p_hat", "q_hat", "r_hat"),
                         lambda m: _odometry(m)),
    "/navigation/errors": (tuple(f"nav_err_{n}" for n in NAV_ERRORS[:9]), lambda m: list(m.data)),
    "/navigation/sd": (tuple(f"sd_{n}" for n in NAV_ERRORS), lambda m: list(m.data)),
    "/navigation/bias": (BIAS_NAMES + tuple(f"{n}_hat" for n in BIAS_NAMES), lambda m: list(m.data)),
}
#: topic -> (Euler-angle columns, the quaternion of one message)
ATTITUDES = {
    "/odom": (("phi", "theta", "psi"), lambda m: _quat(m.pose.pose.orientation)),
    "/control_point/pose": (("phi", "theta", "psi"), lambda m: _quat(m.pose.orientation)),
    "/reference/pose": (("phi_ref", "theta_ref", "psi_ref"), lambda m: _quat(m.pose.orientation)),
    "/tf": (("phi", "theta", "psi"), lambda m: _quat(_transform(m, "base_link_frd").rotation)),
}


def _transform(tf_message, child: str):
    return next(t.transform for t in tf_message.transforms if t.child_frame_id == child)


@pytest.mark.parametrize("kind", KINDS)
def test_each_kind_has_its_topics_and_no_other(bags, kind):
    _, data, _, read = bags[kind]
    for messages in read.values():
        assert set(messages) == EVERY_RUN | ADDED[kind] | ({"/thrusters"} if kind == "thrusters" else set())


@pytest.mark.parametrize("kind", KINDS)
def test_one_message_a_sample_stamped_with_simulation_time_strictly_increasing(bags, kind):
    _, data, _, read = bags[kind]
    expected = [round(t * 1e9) for t in data["t"].tolist()]
    for reader, messages in read.items():
        for topic, items in messages.items():
            times = [t for t, _ in items]
            assert times == (expected[:1] if topic in ONCE else expected), (reader, topic)
            headers = [m.header.stamp for _, m in items if hasattr(m, "header")]
            assert [h.sec * 1_000_000_000 + h.nanosec for h in headers] == times[:len(headers)], (reader, topic)
        assert all(np.all(np.diff([t for t, _ in items]) > 0) for items in messages.values())


@pytest.mark.parametrize("kind", KINDS)
def test_every_value_equals_trajectory_csv_exactly(bags, kind):
    _, data, _, read = bags[kind]
    for reader, messages in read.items():
        for topic, (columns, values) in VALUES.items():
            if topic not in messages:
                assert not all(c in data for c in columns), (kind, topic)
                continue
            got = np.array([values(m) for _, m in messages[topic]])
            want = np.column_stack([data[c] for c in columns])
            assert np.array_equal(got, want, equal_nan=True), (reader, topic)
        if "/thrusters" in messages:
            count = len([c for c in data if c.startswith("thrust_")])
            got = np.array([list(m.data) for _, m in messages["/thrusters"]])
            assert np.array_equal(got, np.column_stack([data[f"thrust_{k}"] for k in range(1, count + 1)]))
            assert messages["/thrusters"][0][1].layout.dim[0].label == ",".join(f"thrust_{k}"
                                                                                for k in range(1, count + 1))
        path = messages["/reference/path"][0][1]
        assert np.array_equal([_vec(p.pose.position) for p in path.poses],
                              np.column_stack([data["xe_ref"], data["ye_ref"], data["ze_ref"]]))


@pytest.mark.parametrize("kind", KINDS)
def test_quaternions_equal_j1_of_the_euler_angles(bags, kind):
    _, data, _, read = bags[kind]
    for reader, messages in read.items():
        for topic, (angles, quaternion) in ATTITUDES.items():
            q = np.array([quaternion(m) for _, m in messages[topic]])
            np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-15)
            matrices = Rotation.from_quat(q).as_matrix()  # scipy's (x, y, z, w): not the code under test
            want = j1(np.column_stack([data[a] for a in angles]))
            assert np.abs(matrices - want).max() < 1e-12, (reader, topic)


def test_a_navigated_run_sends_what_the_filter_estimated_and_how_consistent_it_was(bags):
    """The estimate's pose is J1 of the estimated angles (not the truth's), its NEES and each sensor's NIS are
    trajectory.csv's, NaN where a row had no update of that sensor; the columns name the entries."""
    _, data, _, read = bags["navigated"]
    nis = [c for c in data if c.startswith("nis_")]
    assert nis, "the run's sensors give NIS columns"
    for reader, messages in read.items():
        q = np.array([_quat(m.pose.pose.orientation) for _, m in messages["/navigation/odom"]])
        want = j1(np.column_stack([data[a] for a in ("phi_hat", "theta_hat", "psi_hat")]))
        assert np.abs(Rotation.from_quat(q).as_matrix() - want).max() < 1e-12, reader
        assert not np.allclose(data["x_hat"], data["x"])  # the estimate, not the truth
        consistency = messages["/navigation/consistency"]
        assert consistency[0][1].layout.dim[0].label == ",".join(["nees", *nis])
        got = np.array([list(m.data) for _, m in consistency])
        assert np.array_equal(got, np.column_stack([data[c] for c in ["nees", *nis]]), equal_nan=True), reader
        assert np.isnan(got[:, 1:]).any() and np.isfinite(got[:, 0]).all()


def test_the_columns_of_every_kind_are_all_exported(bags):
    # the water at O of remus100-alos (MSS's changing current) on /water, as every other column on its topic
    assert any(set(OCEAN_NAMES[:3]) <= set(data) for _, data, _, _ in bags.values())
    not_yet: set[str] = set()
    for kind, (folder, data, _, _) in bags.items():
        summary = (folder / "summary.json").read_text()
        covered = {c for topic in topics(data, json.loads(summary)["settings"], summary) for c in topic.columns}
        assert covered == set(data) - {"t"} - not_yet, kind


# --------------------------------------------------------------------------- frames, by hand
def _compose(*transforms):
    """The pose (position, rotation matrix) of the last child in the first parent."""
    position, rotation = np.zeros(3), np.eye(3)
    for t in transforms:
        position = position + rotation @ np.array(_vec(t.translation))
        rotation = rotation @ Rotation.from_quat(_quat(t.rotation)).as_matrix()
    return position, rotation


def _at(tf, child):
    return _transform(tf, child)


def test_a_vehicle_heading_east_at_10_m_depth_is_at_enu_z_minus_10_with_enu_yaw_0(bags, tmp_path):
    """REP 103: ENU = (east, north, up) = (y, x, -z); base_link is FLU; yaw_ENU = pi/2 - psi for a level vehicle."""
    source, data, _, _ = bags["kinematic"]
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "summary.json").write_text((source / "summary.json").read_text())
    control = json.loads((source / "summary.json").read_text())["settings"]["control_point"]
    n = data["t"].size
    psi = np.where(np.arange(n) % 2 == 0, math.pi / 2, 0.0)  # east, north, east, ...
    fixed = dict(data, x=np.full(n, 3.0), y=np.full(n, 4.0), z=np.full(n, 10.0), phi=np.zeros(n),
                 theta=np.zeros(n), psi=psi)
    write_csv(folder / "trajectory.csv", fixed, list(data))
    bag = tmp_path / "hand.mcap"
    export_mcap(folder, bag)
    for k, (_, tf) in enumerate(_rosbags(bag)["/tf"][:2]):
        position, rotation = _compose(_at(tf, "map_ned"), _at(tf, "base_link_frd"), _at(tf, "base_link"))
        np.testing.assert_allclose(position, [4.0, 3.0, -10.0], atol=1e-12)  # 4 m east, 3 m north, 10 m down
        yaw = math.atan2(rotation[1, 0], rotation[0, 0])
        assert yaw == pytest.approx(0.0 if k == 0 else math.pi / 2, abs=1e-12)  # east: ENU yaw 0; north: pi/2
        np.testing.assert_allclose(rotation[:, 2], [0, 0, 1], atol=1e-12)  # base_link's z is up (FLU)
        e, _ = _compose(_at(tf, "map_ned"), _at(tf, "base_link_frd"), _at(tf, "base_link"), _at(tf, "control_point"))
        ahead = np.array([1.0, 0.0]) if k == 0 else np.array([0.0, 1.0])  # E is control[0] m ahead
        np.testing.assert_allclose(e[:2], [4.0, 3.0] + control[0] * ahead, atol=1e-12)


def test_the_frames_parents_are_map_then_map_ned(bags):
    _, _, _, read = bags["fins"]
    tf = read["rosbags"]["/tf"][0][1]
    assert [(t.header.frame_id, t.child_frame_id) for t in tf.transforms] == [
        ("map", "map_ned"), ("map_ned", "base_link_frd"), ("base_link_frd", "base_link"),
        ("base_link", "control_point")]
    odom = read["rosbags"]["/odom"][0][1]
    assert (odom.header.frame_id, odom.child_frame_id) == ("map_ned", "base_link_frd")


# --------------------------------------------------------------------------- the file
def test_the_file_is_a_ros2_bag_indexed_and_compressed(bags):
    _, data, bag, read = bags["thrusters"]
    with open(bag, "rb") as fh:
        reader = make_reader(fh)
        header, summary = reader.get_header(), reader.get_summary()
    assert header.profile == "ros2"
    assert summary is not None and summary.statistics is not None and summary.chunk_indexes
    assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
    assert all(c.message_index_offsets for c in summary.chunk_indexes)  # seekable per channel
    assert sum(c.compressed_size for c in summary.chunk_indexes) < sum(c.uncompressed_size
                                                                       for c in summary.chunk_indexes) / 2
    counts = {summary.channels[i].topic: k for i, k in summary.statistics.channel_message_counts.items()}
    assert counts == {topic: 1 if topic in ONCE else data["t"].size for topic in read["mcap"]}
    assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}


def test_the_definitions_are_ros2_humbles(bags):
    for name in DEFINITIONS:
        theirs = HUMBLE.generate_msgdef(name.replace("/", "/msg/"), ros_version=2)[0]
        assert sorted(definition(name).split("=" * 80)) == sorted(theirs.split("=" * 80)), name


def test_summary_and_markers(bags):
    from auvtrack.vehicles.spheroid import DIAMETER, LENGTH

    folder, data, _, read = bags["path"]
    messages = read["mcap"]
    assert messages["/summary"][0][1].data == (folder / "summary.json").read_text()
    markers = {(m.ns, m.id): m for m in messages["/markers"][0][1].markers}
    assert (HULL_LENGTH, HULL_DIAMETER) == (LENGTH, DIAMETER)
    cylinder, front = markers[("hull", 0)], markers[("hull", 1)]
    assert cylinder.scale.z + 2 * front.scale.x / 2 == pytest.approx(LENGTH)  # the capsule's length, tip to tip
    assert cylinder.header.frame_id == "base_link" and cylinder.frame_locked
    assert np.array_equal([_vec(p) for p in markers[("reference_path", 0)].points],
                          np.column_stack([data["xe_ref"], data["ye_ref"], data["ze_ref"]]))


# --------------------------------------------------------------------------- the command
def _one_line_error(done, *words):
    assert done.returncode == 2, done
    assert done.stderr.startswith("error: ") and done.stderr.count("\n") == 1, done.stderr
    assert "Traceback" not in done.stderr and all(w in done.stderr for w in words), done.stderr


def test_export_writes_run_mcap_into_the_folder_listed_in_its_marker(bags, tmp_path):
    folder = tmp_path / "run"
    import shutil

    shutil.copytree(bags["kinematic"][0], folder)
    done = cli("export", folder)
    assert done.returncode == 0 and "run.mcap" in done.stdout, done
    assert "run.mcap" in json.loads((folder / MARKER).read_text())["files"]
    assert _mcap(folder / "run.mcap").keys() == bags["kinematic"][3]["mcap"].keys()
    out = tmp_path / "elsewhere.mcap"
    assert cli("export", folder, "--format", "mcap", "--out", out).returncode == 0 and out.stat().st_size > 0


def test_bad_input_is_one_line_and_writes_nothing(bags, tmp_path):
    source = bags["thrusters"][0]
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine\n")
    truncated = tmp_path / "truncated"
    truncated.mkdir()
    (truncated / "summary.json").write_text((source / "summary.json").read_text())
    lines = (source / "trajectory.csv").read_text().splitlines(keepends=True)
    (truncated / "trajectory.csv").write_text("".join(lines[:-2]))
    out = tmp_path / "out.mcap"
    _one_line_error(cli("export", tmp_path / "missing", "--out", out), "missing")
    _one_line_error(cli("export", foreign, "--out", out), str(foreign), "not a saved run")
    _one_line_error(cli("export", truncated, "--out", out), "trajectory.csv", "truncated")
    _one_line_error(cli("export", truncated), "trajectory.csv", "truncated")
    _one_line_error(cli("export", source, "--format", "csv"), "--format", "csv")
    _one_line_error(cli("export", source, "--out", tmp_path / "no" / "x.mcap"), "x.mcap", "does not exist")
    _one_line_error(cli("export", source, "--out", tmp_path), str(tmp_path), "is a folder")
    assert sorted(os.listdir(tmp_path)) == ["foreign", "truncated"]
    assert sorted(os.listdir(truncated)) == ["summary.json", "trajectory.csv"]


def test_out_never_replaces_a_runs_files_a_device_a_link_or_a_file_that_is_no_bag(tmp_path):
    """--out replaced whatever it named: a run's own trajectory.csv (the run was lost), /dev/null (as root, a
    regular file took the device's place), a link, the user's scenario. Only a bag, or a new file, is written."""
    folder = tmp_path / "run"
    assert cli("run", "exercise3", "--t-final", "2", "--no-video", "--out", folder).returncode == 0
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    scenario = tmp_path / "mine.toml"
    scenario.write_text("description = 'mine'\n")
    fifo = tmp_path / "fifo.mcap"
    os.mkfifo(fifo)
    old = tmp_path / "old.mcap"
    old.write_bytes(b"an older bag")
    link = tmp_path / "link.mcap"
    link.symlink_to(old)
    for name in ("trajectory.csv", "summary.json", MARKER, "new.mcap"):
        _one_line_error(cli("export", folder, "--out", folder / name), str(folder / name), "run folder")
    _one_line_error(cli("export", folder, "--out", scenario), str(scenario), "not a bag")
    _one_line_error(cli("export", folder, "--out", fifo), str(fifo), "not a regular file")
    _one_line_error(cli("export", folder, "--out", link), str(link), "symbolic link")
    _one_line_error(cli("export", folder, "--out", "/dev/null"), "/dev/null", "not a regular file")
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert scenario.read_text() == "description = 'mine'\n" and old.read_bytes() == b"an older bag"
    assert stat.S_ISFIFO(fifo.lstat().st_mode) and link.is_symlink() and stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert cli("export", folder, "--out", old).returncode == 0 and _mcap(old)  # a bag is replaced whole
    assert cli("export", folder, "--out", folder / "run.mcap").returncode == 0  # the run's own bag


def test_a_failure_while_writing_leaves_the_old_file_and_no_temporary_one(bags, tmp_path, monkeypatch):
    out = tmp_path / "old.mcap"
    out.write_bytes(b"old")

    def broken(path, run):
        Path(path).write_bytes(b"half")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(mcap_writer, "write_mcap", broken)
    done = cli("export", bags["fins"][0], "--out", out)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "No space" in done.stderr, done
    assert out.read_bytes() == b"old" and os.listdir(tmp_path) == ["old.mcap"]


def test_run_mcap_with_force_writes_only_its_own_files_and_a_later_run_removes_the_stale_bag(tmp_path, monkeypatch):
    import auvtrack.cli.run as run_command

    monkeypatch.setattr(run_command, "_write_views", lambda result, folder, video: None)  # pictures: not the point
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    done = cli("run", "exercise3", "--t-final", "1", "--no-video", "--out", out, "--mcap", "--force")
    assert done.returncode == 0, done.stderr
    assert "run.mcap" in done.stdout and "run.mcap" in json.loads((out / MARKER).read_text())["files"]
    assert (out / "notes.txt").read_text() == "mine\n"
    data = read_csv(out / "trajectory.csv")
    odom = _rosbags(out / "run.mcap")["/odom"]
    assert np.array_equal([_vec(m.pose.pose.position) for _, m in odom], np.column_stack([data["x"], data["y"],
                                                                                          data["z"]]))
    assert cli("run", "exercise3", "--t-final", "1", "--no-video", "--out", out).returncode == 0
    assert not (out / "run.mcap").exists() and (out / "notes.txt").exists()


def test_the_foxglove_layout_shows_topics_the_bags_have(bags):
    layout = json.loads((Path(__file__).resolve().parents[1] / "docs" / "foxglove-layout.json").read_text())
    written = set().union(*(set(read["mcap"]) for _, _, _, read in bags.values()))
    panels = layout["configById"]
    named = {p["value"].split(".")[0] for c in panels.values() for p in c.get("paths", [])}
    named |= set(panels["3D!auvtrack"]["topics"]) | {panels["RawMessages!summary"]["topicPath"].split(".")[0]}
    assert named <= written and {"/errors", "/thrusters", "/actuators", "/markers"} <= named
    assert panels["3D!auvtrack"]["layers"]["grid"]["frameId"] == "map"
