"""A hand-made map from Python: rigmap.fit(method="mapping", mapping=...) and fit(prior=...), the
same bits as `rigmap retarget --method mapping` and `--prior`, and a bad map's error."""
import numpy as np
import pytest

import rigmap

MAP = """Default

JawOpen
mouth_open = 0.9

MouthSmileLeft
smile = 0.5

MouthSmileRight
smile = 0.5

(offset)
pucker = 0.1
"""


@pytest.fixture()
def map_txt(tmp_path):
    path = tmp_path / "map.txt"
    path.write_text(MAP)
    return path


def test_mapping_gives_the_bytes_of_the_cli(tmp_path, cli, take, examples_csv, map_txt):
    cli("retarget", "--source", "builtin:performance", "--examples", examples_csv, "--method",
        "mapping", "--mapping", map_txt, "-o", tmp_path / "cli.csv", "--model-out",
        tmp_path / "cli.json")
    model = rigmap.fit(take, examples_csv, method="mapping", mapping=str(map_txt))
    assert model.method == "mapping"
    track = model.apply(take)
    track.write(tmp_path / "py.csv")
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    # The map applied as it is: mouth_open = 0.9 jawOpen, pucker = 0.1, brows = 0.
    jaw = take.values[:, take.channels.index("jawOpen")]
    col = {name: track.values[:, i] for i, name in enumerate(track.channels)}
    assert np.allclose(col["mouth_open"], 0.9 * jaw, atol=1e-12)
    assert np.allclose(col["pucker"], 0.1)
    assert np.all(col["brows"] == 0)


def test_what_a_map_leaves_unbound_is_a_warning(tmp_path, take, examples_csv):
    bad = tmp_path / "extra.txt"
    bad.write_text("JawOpen\nmouth_open = 0.9\nno_such_control = 1\n\nNoSuchCurve\nsmile = 1\n")
    with pytest.warns(UserWarning) as caught:
        rigmap.fit(take, examples_csv, method="mapping", mapping=str(bad))
    messages = [str(w.message) for w in caught]
    assert f"{bad}: 1 controls are not outputs: no_such_control" in messages
    assert f"{bad}: 1 curves are not channels of the source: NoSuchCurve" in messages


def test_mapping_needs_no_examples(take, map_txt):
    model = rigmap.fit(take, method="mapping", mapping=str(map_txt))
    track = model.apply(take)
    assert track.channels == ["mouth_open", "smile", "pucker"]
    with pytest.raises(rigmap.InputError, match="examples"):
        rigmap.fit(take)  # auto needs the posed frames


def test_prior_gives_the_bytes_of_the_cli(tmp_path, cli, take, examples_csv, map_txt):
    cli("retarget", "--source", "builtin:performance", "--examples", examples_csv, "--prior",
        map_txt, "-o", tmp_path / "cli.csv", "--model-out", tmp_path / "cli.json")
    model = rigmap.fit(take, examples_csv, prior=str(map_txt))
    model.apply(take).write(tmp_path / "py.csv")
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    # Only the outputs the map names can take it as their prior; the others choose as without it.
    assert len(model.choices) == model.output_dim == 8
    plain = rigmap.fit(take, examples_csv)
    named = {"mouth_open", "smile", "pucker"}
    for name, (choice, _), (plain_choice, _) in zip(model.output_channels, model.choices,
                                                    plain.choices):
        if name in named:
            continue
        assert "map.txt" not in choice
        assert choice == plain_choice


def test_bad_maps_raise_input_error_with_the_line(tmp_path, take, examples_csv):
    bad = tmp_path / "bad.txt"
    bad.write_text("JawOpen\nmouth_open = 1\nsmile 0.5\n")
    with pytest.raises(rigmap.InputError, match=r"bad\.txt:3:") as caught:
        rigmap.fit(take, examples_csv, method="mapping", mapping=str(bad))
    assert caught.value.line == 3
    unknown = tmp_path / "unknown.txt"
    unknown.write_text("JawOpen\nCTRL_nothing = 1\n")
    with pytest.raises(rigmap.InputError, match="names no control"):
        rigmap.fit(take, examples_csv, prior=str(unknown))
    with pytest.raises(rigmap.InputError, match="mapping"):
        rigmap.fit(take, examples_csv, method="mapping")
    with pytest.raises(rigmap.InputError, match="prior"):
        rigmap.fit(take, examples_csv, method="rls-none-linear", prior=str(bad))


def test_the_job_schema_takes_the_map_keys():
    import json

    import jsonschema

    from conftest import SOURCE_DIR

    schema = json.loads((SOURCE_DIR / "docs" / "job.schema.json").read_text())
    job = {
        "version": 1,
        "source": {"sequence": "builtin:performance", "rig": "builtin:actor"},
        "character": "builtin:character",
        "examples": {"suggest": 6, "artist": "builtin:artist"},
        "methods": [{"name": "mapping", "mapping": "map.txt"}, {"name": "auto", "prior": "map.txt"},
                    "mapping"],
    }
    validator = jsonschema.Draft202012Validator(schema)
    assert [e.message for e in validator.iter_errors(job)] == []
    job["methods"][0]["mapping"] = 3
    assert [e.message for e in validator.iter_errors(job)] != []
