"""Sequences from Python: every format read and written, NumPy views, the CLI's bytes."""
import numpy as np
import pytest

import rigmap


def test_values_is_a_view_of_the_sequence(take):
    values = take.values
    assert values.shape == (take.num_frames, take.num_channels) == (240, 22)
    assert values.dtype == np.float64
    again = take.values
    assert np.shares_memory(values, again)  # no copy: both views of the one matrix
    column = take.channel(take.channels[3])
    assert np.shares_memory(column, values)
    assert np.array_equal(column, values[:, 3])


def test_writing_into_values_changes_the_sequence(tmp_path):
    s = rigmap.Sequence(np.zeros((3, 2)), ["a", "b"])
    s.values[1, 1] = 0.5
    s.write(tmp_path / "s.csv")
    assert (tmp_path / "s.csv").read_text() == "frame,a,b\n0,0,0\n1,0,0.5\n2,0,0\n"


def test_a_sequence_from_arrays_round_trips_through_every_writable_format(tmp_path):
    rng = np.random.default_rng(7)
    values = rng.uniform(-1, 1, (12, 3))
    s = rigmap.Sequence(values, ["jaw", "smile", "brow"], frames=np.arange(12) * 2 + 5, fps=24)
    assert list(s.frames) == list(range(5, 29, 2))
    s.write(tmp_path / "t.csv")
    s.write(tmp_path / "t.anim", node="face")
    csv = rigmap.read_sequence(tmp_path / "t.csv", fps=24)
    assert np.array_equal(csv.values, values)  # shortest round-trip text: lossless
    assert csv.channels == s.channels and np.array_equal(csv.frames, s.frames) and csv.fps == 24
    anim = rigmap.read_sequence(tmp_path / "t.anim")
    assert anim.fps == 24 and anim.channels == s.channels
    # .anim samples every integer frame from the first key to the last (linear between keys).
    assert anim.num_frames == 27 - 5 + 1
    rows = [anim.row_of_frame(f) for f in s.frames]
    assert np.allclose(anim.values[rows], values, atol=1e-12)


def test_validity_is_written_and_read(tmp_path):
    s = rigmap.Sequence(np.ones((4, 1)), ["x"], valid=[True, False, True, True])
    assert s.num_valid == 3 and list(s.valid) == [True, False, True, True]
    s.write(tmp_path / "v.csv")
    back = rigmap.read_sequence(tmp_path / "v.csv")
    assert list(back.valid) == [True, False, True, True]
    s.write(tmp_path / "d.csv", drop_invalid=True)
    assert list(rigmap.read_sequence(tmp_path / "d.csv").frames) == [0, 2, 3]


def test_live_link_face_take(shared_data):
    take = rigmap.read_sequence(shared_data / "livelinkface" / "apfel.csv")
    assert take.format == "livelinkface"
    assert take.num_frames == 1926 and take.num_channels == 61 and take.fps == 30
    assert take.num_valid == 1926 - 35
    assert len(take.timecodes) == take.num_frames
    assert not take.values[~take.valid].any()  # rows of lost frames hold 0


def test_maya_anim_with_a_node(shared_data):
    files = sorted((shared_data / "maya-anim").glob("*.anim"))
    if not files:
        pytest.skip("no .anim in the shared data")
    s = rigmap.read_sequence(files[0])
    assert s.format == "anim" and s.num_channels > 0 and s.num_frames > 0


def test_the_same_bytes_as_rigmap_convert(tmp_path, cli, take):
    for name, node in (("take.anim", "face"), ("take.csv", "rig")):
        cli("convert", "builtin:performance", tmp_path / ("cli_" + name), "--node", node)
        take.write(tmp_path / ("py_" + name), node=node)
        assert (tmp_path / ("py_" + name)).read_bytes() == (tmp_path / ("cli_" + name)).read_bytes()


def test_picking_channels(tmp_path, take):
    take.write(tmp_path / "two.csv", channels=["jawOpen", "eyeBlink_L"])
    two = rigmap.read_sequence(tmp_path / "two.csv")
    assert two.channels == ["jawOpen", "eyeBlinkLeft"] or len(two.channels) == 2
    assert np.array_equal(two.values[:, 0], take.channel("jawOpen"))


def test_a_0_to_100_take_reads_as_the_cli_reads_it(tmp_path, cli):
    # iFacialMocap-style values (0-100): every front door scales them x0.01 by default.
    values = np.array([[0.0, 12.5], [48.5, 3.0], [20.0, 0.5]])
    rigmap.Sequence(values, ["jawOpen", "mouthSmileLeft"]).write(tmp_path / "take.csv")
    cli("convert", tmp_path / "take.csv", tmp_path / "converted.csv")
    converted = rigmap.read_sequence(tmp_path / "converted.csv", scale=1)
    take = rigmap.read_sequence(tmp_path / "take.csv")
    assert np.array_equal(take.values, converted.values)
    assert np.allclose(take.values, values * 0.01)
    assert np.array_equal(rigmap.read_sequence(tmp_path / "take.csv", scale=1).values, values)
    assert np.array_equal(rigmap.read_sequence(tmp_path / "take.csv", scale="auto").values,
                          take.values)


def test_mirror_and_swap_read_a_source_as_the_commands_do(tmp_path, cli):
    take = tmp_path / "lr.csv"
    take.write_text("frame,EyeBlinkLeft,EyeBlinkRight,MouthLeft,MouthRight,HeadYaw\n"
                    "0,10,20,30,40,0.5\n")
    s = rigmap.read_sequence(take, mirror=True, swap=["EyeBlinkLeft,EyeBlinkRight"])
    # x0.01 (0-100), the mirror trades both pairs and negates the yaw, the swap trades one back
    assert s.channel("EyeBlinkLeft")[0] == pytest.approx(0.1)
    assert s.channel("MouthLeft")[0] == pytest.approx(0.4)
    assert s.channel("HeadYaw")[0] == pytest.approx(-0.5)
    assert any(n.startswith("mirror: traded 2") for n in s.notes)
    # the command reads it to the same values
    out = tmp_path / "lr_cli.csv"
    cli("convert", "--mirror", "--swap", "EyeBlinkLeft,EyeBlinkRight", take, out)
    cli = rigmap.read_sequence(out, scale=1)
    assert np.array_equal(cli.values, s.values)
    with pytest.raises(rigmap.InputError, match="no channel MouthSide"):
        rigmap.read_sequence(take, swap=["MouthLeft,MouthSide"])
    with pytest.raises(rigmap.InputError, match="expected two channel names"):
        rigmap.read_sequence(take, swap=["MouthLeft"])
