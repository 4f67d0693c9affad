"""fit(neutral=...) records the take's neutral; Model.apply(neutral=...) calibrates another take
onto it, as `rigmap retarget --neutral` and `rigmap apply --neutral` do."""
import numpy as np
import pytest

import rigmap


def takes():
    """Take A (rest (0.05, 0.1, 0.02) on every 10th frame) and take B (its rest 0.04 higher)."""
    t = np.arange(100) / 9.0
    a = np.stack([0.45 + 0.3 * np.sin(t), 0.4 + 0.2 * np.cos(1.3 * t),
                  0.22 + 0.15 * np.sin(2.1 * t)], axis=1)
    a[::10] = [0.05, 0.1, 0.02]
    names = ["jawOpen", "mouthSmileLeft", "browInnerUp"]
    return rigmap.Sequence(a, names), rigmap.Sequence(a + 0.04, names)


def examples():
    frames = [0, 17, 45, 71, 99]
    values = np.array([[0.0], [0.6], [0.9], [0.3], [0.5]])
    return rigmap.Sequence(values, ["ctrl_jaw"], frames=frames)


def test_apply_on_another_take_calibrates_onto_the_fit_takes_neutral(tmp_path, cli):
    a, b = takes()
    model = rigmap.fit(a, examples(), method="rls-none-linear", neutral="auto")
    assert model.neutral == pytest.approx([0.05, 0.1, 0.02], abs=1e-12)
    fitted = model.apply(a).values
    assert np.abs(model.apply(b).values - fitted).max() > 0.01
    assert np.abs(model.apply(b, neutral="auto").values - fitted).max() < 1e-9
    assert np.abs(model.apply(b, neutral=20).values - fitted).max() < 1e-9
    # Saved and loaded, the neutral is kept; `rigmap apply --neutral` gives the same numbers.
    model.save(tmp_path / "model.json")
    loaded = rigmap.load_model(tmp_path / "model.json")
    assert loaded.neutral == model.neutral
    b.write(tmp_path / "b.csv")
    cli("apply", "--model", tmp_path / "model.json", "--source", tmp_path / "b.csv",
        "--neutral", "auto", "-o", tmp_path / "cli.csv")
    assert np.abs(rigmap.read_sequence(tmp_path / "cli.csv").values
                  - model.apply(tmp_path / "b.csv", neutral="auto").values).max() < 1e-12
    # Without neutral=, the model records none.
    assert rigmap.fit(a, examples(), method="rls-none-linear").neutral is None


@pytest.mark.parametrize("bad, shown", [("sideways", "'sideways'"), (-3, "'-3'"), (2.5, "2.5"),
                                        (True, "True")])
def test_bad_neutral_values_raise_input_error_naming_the_keyword(bad, shown):
    a, b = takes()
    with pytest.raises(rigmap.InputError, match="neutral") as caught:
        rigmap.fit(a, examples(), method="rls-none-linear", neutral=bad)
    assert shown in str(caught.value)
    model = rigmap.fit(a, examples(), method="rls-none-linear", neutral="auto")
    with pytest.raises(rigmap.InputError, match="neutral"):
        model.apply(b, neutral=bad)


def test_a_frame_outside_the_take_or_a_model_without_neutral_is_refused(tmp_path):
    a, b = takes()
    with pytest.raises(rigmap.InputError, match="frame 500 is not a frame"):
        rigmap.fit(a, examples(), method="rls-none-linear", neutral=500)
    # A take read from a file is named by it, as `rigmap retarget --neutral` names it.
    a.write(tmp_path / "a.csv")
    with pytest.raises(rigmap.InputError, match="frame 500 is not a frame of .*a\\.csv"):
        rigmap.fit(str(tmp_path / "a.csv"), examples(), method="rls-none-linear", neutral=500)
    plain = rigmap.fit(a, examples(), method="rls-none-linear")
    with pytest.raises(rigmap.InputError, match="records no neutral"):
        plain.apply(b, neutral="auto")
