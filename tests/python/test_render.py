"""Offscreen frames as arrays: the pixels `rigmap render` and `rigmap compare` write."""
import numpy as np
import pytest

import rigmap


@pytest.fixture(scope="module")
def track(take, examples_csv, tmp_path_factory):
    path = tmp_path_factory.mktemp("render") / "track.csv"
    rigmap.fit(take, examples_csv).apply(take).write(path)
    return path


def test_render_is_the_frame_rigmap_render_writes(tmp_path, cli, track):
    cli("render", "--rig", "builtin:character", "--params", track, "--frames", "30-31",
        "--size", "96x64", "--view", "three-quarter", "-o", tmp_path / "cli")
    for frame in (30, 31):
        expected = rigmap.read_image(tmp_path / "cli" / f"frame_{frame:05d}.png")
        image = rigmap.render("builtin:character", track=track, frame=frame, size=(96, 64),
                              view="three-quarter")
        assert image.shape == (64, 96, 3) and image.dtype == np.uint8
        assert np.array_equal(image, expected)
    # The same parameters given as numbers draw the same pixels.
    character = rigmap.load_rig("builtin:character")
    params = character.parameters_at(rigmap.read_sequence(track), 30)
    by_value = rigmap.render(character, params, size=(96, 64), view="three-quarter")
    assert np.array_equal(by_value, rigmap.read_image(tmp_path / "cli" / "frame_00030.png"))
    assert not np.array_equal(by_value, rigmap.render(character, size=(96, 64),
                                                      view="three-quarter"))


def test_a_comparison_frame_is_rigmap_compares(tmp_path, cli, track):
    cli("compare", "--source", "builtin:performance", "--panel", f"auto=builtin:character:{track}",
        "--frames", "10-19", "--every", "3", "--size", "64x64", "--plot", "mouth_open,smile",
        "-o", tmp_path / "cli")
    comparison = rigmap.Comparison([("auto", "builtin:character", track)],
                                   source="builtin:performance", size=64,
                                   plot=["mouth_open", "smile"], frames=(10, 19), every=3)
    assert comparison.frames == [10, 13, 16, 19]
    for frame in comparison.frames:
        expected = rigmap.read_image(tmp_path / "cli" / f"frame_{frame:05d}.png")
        assert np.array_equal(comparison.render(frame), expected)
    assert (comparison.height, comparison.width, 3) == expected.shape
    done = []
    comparison.write(tmp_path / "py", progress=lambda d, t: done.append((d, t)))
    assert done[-1] == (4, 4)
    for frame in comparison.frames:
        name = f"frame_{frame:05d}.png"
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    with pytest.raises(rigmap.InputError, match="not a frame"):
        comparison.render(11)


def test_a_comparison_with_a_truth_is_rigmap_compares(tmp_path, cli, track, examples_csv,
                                                      monkeypatch):
    """truth=, examples=, burnins=, shot=: the truth panel, the error view under the method, the
    guess marks and the burn-ins, as `compare --truth --examples --burnins --shot` draws them."""
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")  # the burn-ins' date, for both
    fitted = rigmap.read_sequence(track, scale=1)
    truth = rigmap.Sequence(fitted.values * 0.7, fitted.channels, frames=fitted.frames,
                            fps=fitted.fps)
    truth.write(tmp_path / "truth.csv")
    cli("compare", "--source", "builtin:performance", "--panel", f"auto=builtin:character:{track}",
        "--truth", tmp_path / "truth.csv", "--examples", examples_csv, "--error-max", 4,
        "--frames", "20-60", "--every", 20, "--size", "64x64", "--plot", "mouth_open",
        "--burnins", "--shot", "sh010", "-o", tmp_path / "cli")
    comparison = rigmap.Comparison([("auto", "builtin:character", track)],
                                   source="builtin:performance", truth=tmp_path / "truth.csv",
                                   examples=examples_csv, error_max=4, size=64,
                                   plot=["mouth_open"], frames=(20, 60), every=20, burnins=True,
                                   shot="sh010")
    assert comparison.frames == [20, 40, 60]
    for frame in comparison.frames:
        expected = rigmap.read_image(tmp_path / "cli" / f"frame_{frame:05d}.png")
        assert np.array_equal(comparison.render(frame), expected), frame
    # Two rows of panels (source, truth, method over a blank, a blank and the error view).
    plain = rigmap.Comparison([("auto", "builtin:character", track)],
                              source="builtin:performance", size=64, plot=["mouth_open"],
                              frames=(20, 60), every=20)
    assert comparison.height >= plain.height + 64
    assert comparison.width > plain.width
    with pytest.raises(rigmap.InputError, match="error_max"):
        rigmap.Comparison([("auto", "builtin:character", track)], truth=track, error_max=-1)
    with pytest.raises(rigmap.InputError, match="examples needs source"):
        rigmap.Comparison([("auto", "builtin:character", track)], examples=examples_csv)


def test_images_and_plots_round_trip(tmp_path):
    plot = rigmap.line_plot({"a": ([0, 1, 2], [0, 1, 4]), "b": ([0, 1, 2], [1, 1, 1])},
                            title="t", width=320, height=200)
    assert plot.shape == (200, 320, 3) and len(np.unique(plot.reshape(-1, 3), axis=0)) > 4
    rigmap.write_image(plot, tmp_path / "plot.png")
    assert np.array_equal(rigmap.read_image(tmp_path / "plot.png"), plot)


def test_the_studio_look_is_rigmap_render_look_studio(tmp_path, cli, track):
    cli("render", "--rig", "builtin:character", "--params", track, "--frames", "30-30",
        "--size", "64x64", "--look", "studio", "-o", tmp_path / "cli")
    studio = rigmap.render("builtin:character", track=track, frame=30, size=64, look="studio")
    assert np.array_equal(studio, rigmap.read_image(tmp_path / "cli" / "frame_00030.png"))
    assert np.array_equal(studio, rigmap.render("builtin:character", track=track, frame=30,
                                                size=64))  # studio is the default
    flat = rigmap.render("builtin:character", track=track, frame=30, size=64, look="flat")
    assert not np.array_equal(studio, flat)
    comparison = rigmap.Comparison([("auto", "builtin:character", track)], size=64,
                                   frames=(30, 30), look="studio")
    assert comparison.render(30).shape[2] == 3
    with pytest.raises(rigmap.InputError, match="look: unknown look 'shiny'"):
        rigmap.render("builtin:character", size=64, look="shiny")
