"""Adjustments after the model from Python: fit(adjust=...), Model.apply(adjust=...),
Model.adjustments, the bytes of `rigmap retarget --adjust`, and the errors' key paths."""
import numpy as np
import pytest

import rigmap

JAW = "mouth_open:gain=2,offset=0.05,min=0.1,max=1.2"
SMILE = "smile:curve=0:0;0.5:0.8;1:1"


def smile_curve(x):
    return np.interp(x, [0, 0.5, 1], [0, 0.8, 1])  # holds the end values outside


def test_fit_with_adjust_gives_the_bytes_of_rigmap_retarget(tmp_path, cli, take, examples_csv):
    cli("retarget", "--source", "builtin:performance", "--examples", examples_csv, "--method",
        "rls-none-linear", "--adjust", JAW, "--adjust", SMILE, "-o", tmp_path / "cli.csv",
        "--model-out", tmp_path / "cli.json")
    model = rigmap.fit(take, examples_csv, method="rls-none-linear", adjust=[JAW, SMILE])
    model.apply(take).write(tmp_path / "py.csv")
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    # The dict form is the same adjustment.
    as_dict = rigmap.fit(take, examples_csv, method="rls-none-linear", adjust={
        "mouth_open": {"gain": 2, "offset": 0.05, "min": 0.1, "max": 1.2},
        "smile": {"curve": [[0, 0], [0.5, 0.8], [1, 1]]}})
    assert as_dict.to_json() == model.to_json()
    assert model.adjustments == {
        "mouth_open": {"gain": 2.0, "offset": 0.05, "min": 0.1, "max": 1.2, "curve": []},
        "smile": {"gain": 1.0, "offset": 0.0, "min": -np.inf, "max": np.inf,
                  "curve": [(0.0, 0.0), (0.5, 0.8), (1.0, 1.0)]}}


def test_the_numbers_follow_gain_offset_clamp_curve(take, examples_csv):
    plain = rigmap.fit(take, examples_csv, method="rls-none-linear")
    adjusted = rigmap.fit(take, examples_csv, method="rls-none-linear", adjust=[JAW, SMILE])
    y = plain.apply(take)
    a = adjusted.apply(take)
    jaw, smile = y.channels.index("mouth_open"), y.channels.index("smile")
    np.testing.assert_allclose(a.values[:, jaw], np.clip(2 * y.values[:, jaw] + 0.05, 0.1, 1.2),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.values[:, smile], smile_curve(y.values[:, smile]), rtol=0,
                               atol=1e-12)
    others = [j for j in range(y.num_channels) if j not in (jaw, smile)]
    assert np.array_equal(a.values[:, others], y.values[:, others])
    # apply(adjust=) lays its keys over the model's: the gain back to 1, the clamp kept.
    over = adjusted.apply(take, adjust={"mouth_open": {"gain": 1}})
    np.testing.assert_allclose(over.values[:, jaw], np.clip(y.values[:, jaw] + 0.05, 0.1, 1.2),
                               rtol=0, atol=1e-12)
    assert np.array_equal(over.values[:, smile], a.values[:, smile])


def test_bad_adjustments_name_the_key(take, examples_csv):
    with pytest.raises(rigmap.InputError, match=r"adjust\.mouth_open\.gain: expected a number"):
        rigmap.fit(take, examples_csv, adjust={"mouth_open": {"gain": "2"}})
    with pytest.raises(rigmap.InputError, match=r"adjust: unknown output 'mouht_open' \(outputs: "):
        rigmap.fit(take, examples_csv, adjust="mouht_open:gain=2")
    with pytest.raises(rigmap.InputError,
                       match=r"adjust\.smile\.curve\[1\]: points must be sorted by input"):
        rigmap.fit(take, examples_csv, adjust={"smile": {"curve": [[1, 0], [0, 1]]}})
    with pytest.raises(rigmap.InputError, match=r"adjust: expected a dict"):
        rigmap.fit(take, examples_csv, adjust=2)
