"""Rigs from Python: any spec, parameters and ranges, evaluation (`rigmap pose`'s mesh), binding
a track, the rig-space solve (`rigmap solve`)."""
import json

import numpy as np
import pytest

import rigmap


@pytest.fixture(scope="module")
def character():
    return rigmap.load_rig("builtin:character")


def test_parameters_and_ranges(character):
    names = character.parameter_names
    assert names == ["mouth_open", "smile", "pucker", "brows", "blink_L", "blink_R", "eyes_x",
                     "eyes_y"]
    assert character.ranges["smile"] == (-1.0, 1.0) and character.ranges["mouth_open"] == (0.0, 1.0)
    assert np.array_equal(character.parameter_min, [character.ranges[n][0] for n in names])
    assert np.array_equal(character.parameter_max, [character.ranges[n][1] for n in names])
    assert character.parameter_defaults.shape == (8,)
    assert {c["name"] for c in character.controls} == set(names)
    assert character.num_vertices == 12954 == character.neutral.shape[0]
    assert character.triangles.max() < character.num_vertices


def test_a_rig_without_controls_is_driven_by_its_shapes():
    actor = rigmap.load_rig("builtin:actor")
    assert actor.controls == [] and "jawOpen" in actor.parameter_names
    assert actor.parameter_names == [s for s in actor.shape_names if s in actor.parameter_names]


def test_evaluate_is_rigmap_pose(tmp_path, cli, character):
    cli("pose", "--rig", "builtin:character", "--set", "smile=0.8", "--set", "mouth_open=0.4",
        "-o", tmp_path / "cli.obj")
    params = {"smile": 0.8, "mouth_open": 0.4}
    character.write_obj(tmp_path / "py.obj", params)
    assert (tmp_path / "py.obj").read_bytes() == (tmp_path / "cli.obj").read_bytes()
    vertices, normals = character.evaluate(params)
    assert vertices.dtype == np.float32 and vertices.shape == (12954, 3) == normals.shape
    read, triangles = rigmap.read_mesh(tmp_path / "cli.obj")  # the OBJ holds 7 digits
    assert np.allclose(vertices, read, rtol=1e-6, atol=1e-6)
    assert np.array_equal(triangles, character.triangles)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-4)
    neutral, _ = character.evaluate()
    assert np.array_equal(neutral, character.neutral)
    # Values are clamped to the ranges, as `rigmap pose` does.
    assert np.array_equal(character.evaluate({"smile": 5})[0], character.evaluate({"smile": 1})[0])


def test_a_track_frame_poses_as_pose_params_frame(tmp_path, cli, character, take, examples_csv):
    track = rigmap.fit(take, examples_csv).apply(take)
    track.write(tmp_path / "track.csv")
    cli("pose", "--rig", "builtin:character", "--params", tmp_path / "track.csv", "--frame", 42,
        "-o", tmp_path / "cli.obj")
    params = character.parameters_at(track, 42)
    assert np.array_equal(params, character.bind(track)[track.row_of_frame(42)])
    character.write_obj(tmp_path / "py.obj", params)
    assert (tmp_path / "py.obj").read_bytes() == (tmp_path / "cli.obj").read_bytes()


def test_the_rig_space_solve_recovers_a_pose_as_rigmap_solve(tmp_path, cli, character):
    truth = {"smile": 0.5, "mouth_open": 0.3, "brows": -0.4, "blink_L": 0.7}
    character.write_obj(tmp_path / "target.obj", truth)
    target, _ = rigmap.read_mesh(tmp_path / "target.obj")
    solved = character.solve(target.astype(np.float64))
    for name, value in truth.items():
        assert abs(solved["parameters"][character.parameter_names.index(name)] - value) < 1e-3
    assert solved["residual_rms"] < 1e-4
    cli("solve", "--rig", "builtin:character", "--mesh", tmp_path / "target.obj",
        "-o", tmp_path / "cli.csv")
    from_cli = rigmap.read_sequence(tmp_path / "cli.csv")
    assert from_cli.channels == character.parameter_names
    sequence = character.solve_sequence([target.astype(np.float64)])
    assert np.array_equal(sequence, from_cli.values)  # the CSV holds round-trip text


def test_a_rig_description_with_a_data_root(tmp_path, character):
    (tmp_path / "data").mkdir()
    character.write_obj(tmp_path / "data" / "face.obj")
    spec = tmp_path / "face.rig.json"
    spec.write_text(json.dumps({
        "format": "rigmap-rig", "version": 1, "name": "nudged", "neutral": "data:face.obj",
        "shapes": [{"name": "nudge", "vertices": [0, 5], "deltas": [[0, 0.25, 0], [0.5, 0, 0]]}],
        "controls": [{"name": "up", "min": 0, "max": 2,
                      "drives": [{"shape": "nudge", "keys": [[0, 0], [2, 1]]}]}]}))
    rig = rigmap.load_rig(spec, data_root=tmp_path / "data")
    assert rig.parameter_names == ["up"] and rig.ranges == {"up": (0.0, 2.0)}
    assert rig.shape_names == ["nudge"] and rig.controls[0]["drives"] == ["nudge"]
    neutral, _ = rig.evaluate()
    posed, _ = rig.evaluate([1.0])  # the curve: weight 0.5 at up = 1
    moved = np.flatnonzero(np.any(posed != neutral, axis=1))
    assert list(moved) == [0, 5]
    assert np.allclose(posed[0] - neutral[0], [0, 0.125, 0]) and np.allclose(posed[5] - neutral[5], [0.25, 0, 0])
    with pytest.raises(rigmap.InputError, match="no such mesh file"):
        rigmap.load_rig(spec, data_root=tmp_path / "elsewhere")


def test_gltf_morph_targets(shared_data):
    files = sorted((shared_data / "robotexpressive").glob("*.glb"))
    if not files:
        pytest.skip("no .glb in the shared data")
    robot = rigmap.load_rig(files[0])
    assert {"Angry", "Surprised", "Sad"} <= set(robot.parameter_names)
