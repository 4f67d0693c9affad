"""Bad input raises rigmap.InputError carrying the file, line and column (exit 2 on the CLI)."""
import numpy as np
import pytest

import rigmap


def test_a_bad_cell_names_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("frame,a,b\n0,0.5,1\n1,NaN,2\n")
    with pytest.raises(rigmap.InputError) as caught:
        rigmap.read_sequence(bad)
    e = caught.value
    assert (e.file, e.line, e.column) == (str(bad), 3, 3)
    assert "expected a finite number" in str(e) and str(e).startswith(f"{bad}:3:3:")
    assert isinstance(e, rigmap.Error) and isinstance(e, RuntimeError)


def test_a_truncated_anim_names_its_line(tmp_path):
    cut = tmp_path / "cut.anim"
    cut.write_text("animVersion 1.1;\ntimeUnit ntsc;\nanim rig.jawOpen jawOpen rig 0 1 0;\n"
                   "animData {\n  keys {\n    0 0 linear linear 1 1 0;\n")
    with pytest.raises(rigmap.InputError, match="truncated") as caught:
        rigmap.read_sequence(cut)
    assert caught.value.file == str(cut) and caught.value.line > 0


def test_a_missing_file_and_an_unknown_builtin():
    with pytest.raises(rigmap.InputError, match="nope.csv"):
        rigmap.read_sequence("/nonexistent/nope.csv")
    with pytest.raises(rigmap.InputError):
        rigmap.read_sequence("builtin:nothing")


def test_a_bad_rig_description_names_the_key(tmp_path):
    rig = tmp_path / "bad.rig.json"
    rig.write_text('{"format": "rigmap-rig", "version": 1, "neutral": "builtin:character",'
                   ' "controls": [{"name": "x", "gruop": "mouth"}]}')
    with pytest.raises(rigmap.InputError, match="gruop") as caught:
        rigmap.load_rig(str(rig))
    assert caught.value.file == str(rig) and "controls[0]" in caught.value.where


def test_bad_fits(take, examples_csv, tmp_path):
    with pytest.raises(rigmap.InputError, match="unknown solver 'svm'"):
        rigmap.fit(take, examples_csv, method="svm-lle-rbf")
    with pytest.raises(rigmap.InputError, match="alpha"):
        rigmap.fit(take, examples_csv, method="rls-lle-rbf", alpha=-1)
    with pytest.raises(rigmap.InputError, match="auto takes no hyperparameters"):
        rigmap.fit(take, examples_csv, alpha=0.1)
    with pytest.raises(TypeError, match="unexpected option 'alpah'"):
        rigmap.fit(take, examples_csv, method="rls-lle-rbf", alpah=0.1)
    far = tmp_path / "far.csv"
    far.write_text("frame,mouth_open\n1,0.5\n500,1\n")
    with pytest.raises(rigmap.InputError, match="not a frame of") as caught:
        rigmap.fit(take, far)
    assert caught.value.file == str(far)
    one = tmp_path / "one.csv"
    one.write_text("frame,mouth_open\n1,0.5\n")
    with pytest.raises(rigmap.InputError):
        rigmap.fit(take, one)
    with pytest.raises(rigmap.InputError, match="-k|more"):
        rigmap.suggest(take, k=10000)


def test_a_model_applied_to_a_take_without_its_channels(take, examples_csv):
    model = rigmap.fit(take, examples_csv)
    other = rigmap.Sequence(np.zeros((5, 1)), ["unrelated"])
    with pytest.raises(rigmap.InputError, match="lacks"):
        model.apply(other)
    with pytest.raises(ValueError):
        model.predict(np.zeros((5, 1)))


def test_bad_parameters_and_targets():
    character = rigmap.load_rig("builtin:character")
    with pytest.raises(rigmap.InputError, match="no such parameter"):
        character.evaluate({"smiel": 1})
    with pytest.raises(rigmap.InputError, match="expected the rig's 8"):
        character.evaluate([0.0, 1.0])
    with pytest.raises(rigmap.InputError, match="not finite"):
        character.evaluate({"smile": float("nan")})
    with pytest.raises(rigmap.InputError, match="x 3 vertices"):
        character.solve(np.zeros((10, 3)))
    with pytest.raises(rigmap.InputError, match="none of its channels names a parameter"):
        character.bind(rigmap.Sequence(np.zeros((2, 1)), ["unrelated"]))
    with pytest.raises(rigmap.InputError, match="size"):
        rigmap.render(character, size=(1, 1))
    with pytest.raises(rigmap.InputError, match="view"):
        rigmap.render(character, size=16, view="top")


def test_sequences_refuse_mismatched_arrays():
    with pytest.raises(ValueError, match="channel names"):
        rigmap.Sequence(np.zeros((3, 2)), ["a"])
    with pytest.raises(ValueError, match="increasing"):
        rigmap.Sequence(np.zeros((3, 1)), ["a"], frames=[0, 2, 1])
    with pytest.raises(ValueError, match="flags"):
        rigmap.Sequence(np.zeros((3, 1)), ["a"], valid=[True])
