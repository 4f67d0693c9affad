"""suggest, fit, apply, save / load: the same bits as `rigmap suggest`, `retarget`, `apply`."""
import threading
import time

import numpy as np
import pytest

import rigmap


def test_suggest_prints_what_the_cli_prints(cli, take, examples_csv):
    for strategy in ("medoids", "farthest", "ted", "coverage"):
        cli_frames = [int(x) for x in cli("suggest", "--source", "builtin:performance", "-k", 6,
                                          "--strategy", strategy).split()]
        assert rigmap.suggest(take, k=6, strategy=strategy) == cli_frames
    extended = [int(x) for x in cli("suggest", "--source", "builtin:performance", "-k", 3,
                                    "--examples", examples_csv).split()]
    assert rigmap.suggest(take, k=3, examples=examples_csv) == extended


def test_the_built_in_artist_poses_what_suggest_pose_to_writes(take, examples_csv):
    posed = rigmap.builtin_artist_pose(take, rigmap.suggest(take, k=10))
    cli_posed = rigmap.read_sequence(examples_csv)
    assert posed.channels == cli_posed.channels
    assert np.array_equal(posed.frames, cli_posed.frames)
    assert np.array_equal(posed.values, cli_posed.values)


@pytest.mark.parametrize("method, extra", [
    ("auto", []),
    ("rls-lle-rbf", ["--method", "rls-lle-rbf"]),
    ("svr-laplacian-linear", ["--method", "svr-laplacian-linear", "--C", "10"]),
])
def test_fit_gives_the_bytes_of_rigmap_retarget(tmp_path, cli, take, examples_csv, method, extra):
    cli("retarget", "--source", "builtin:performance", "--examples", examples_csv, *extra,
        "-o", tmp_path / "cli.csv", "--model-out", tmp_path / "cli.json")
    options = {"C": 10.0} if method.startswith("svr") else {}
    model = rigmap.fit(take, examples_csv, method=method, **options)
    assert model.method == method
    model.apply(take).write(tmp_path / "py.csv")
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    if method == "auto":
        assert len(model.choices) == model.output_dim == 8
        assert all(isinstance(c, str) and loo >= 0 for c, loo in model.choices)


def test_select_loo_and_smoothing_match_the_cli(tmp_path, cli, take, examples_csv):
    cli("retarget", "--source", "builtin:performance", "--examples", examples_csv, "--method",
        "rls-none-rbf", "--select", "loo", "--smooth", "0.1", "-o", tmp_path / "cli.csv",
        "--model-out", tmp_path / "cli.json")
    model = rigmap.fit(take, examples_csv, method="rls-none-rbf", select="loo", smooth=0.1)
    assert model.selection["candidates"] > 1 and model.smooth_seconds == 0.1
    model.apply(take).write(tmp_path / "py.csv")
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()


def test_a_loaded_model_applies_as_rigmap_apply(tmp_path, cli, take, examples_csv):
    model = rigmap.fit(take, rigmap.read_sequence(examples_csv, any_frame_order=True))
    model.save(tmp_path / "m.json")
    assert model.to_json() == (tmp_path / "m.json").read_text()
    cli("apply", "--model", tmp_path / "m.json", "--source", "builtin:performance",
        "-o", tmp_path / "cli.csv")
    loaded = rigmap.load_model(tmp_path / "m.json")
    assert loaded.method == "auto" and loaded.input_channels == take.channels
    loaded.apply("builtin:performance").write(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    # predict() is the bare mapping: the same numbers on a take where every frame is valid.
    assert np.array_equal(loaded.predict(take.values), loaded.apply(take).values)
    # The notes beside the model (auto's choices) are not read back; the model itself is.
    assert loaded.choices == [] and "auto_choices" not in loaded.to_json()
    assert rigmap.load_model(tmp_path / "m.json").to_json() == loaded.to_json()


def test_fit_releases_the_gil(take, examples_csv):
    examples = rigmap.read_sequence(examples_csv)
    span = {}

    def work():
        span["start"] = time.perf_counter()
        rigmap.fit(take, examples, method="rls-lle-rbf", select="loo")  # one call, ~0.1 s
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    # With the GIL held through the call this thread could not run between start and end.
    inside = [t for t in ticks if span["start"] < t < span["end"]]
    assert len(inside) >= 3, (span, len(ticks))
