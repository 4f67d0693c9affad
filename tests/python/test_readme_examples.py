"""The manual's Python examples, taken from docs/python.md itself: the notebook runs, the Blender
script runs under `blender -b` where Blender is installed, the Maya snippet is only compiled."""
import os
import re
import shutil
import subprocess

import pytest

import rigmap
from conftest import SOURCE_DIR


def examples():
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    named = {}
    for block in blocks:
        first = block.splitlines()[0]
        assert first.startswith("# example: "), first
        named[first[len("# example: "):]] = block
    assert set(named) == {"notebook", "blender", "maya"}
    return named


def test_the_notebook_fits_plots_and_renders(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(examples()["notebook"], "docs/python.md (notebook)", "exec"), {})
    track = rigmap.read_sequence("track.anim")
    assert track.channels[:2] == ["mouth_open", "smile"]
    assert rigmap.load_model("model.json").method == "auto"
    for name, shape in (("pose.png", (256, 256, 3)), ("track.png", None), ("compare.png", None)):
        image = rigmap.read_image(name)
        assert shape is None or image.shape == shape
        assert image.std() > 0  # something was drawn


def test_the_blender_script_keys_shape_keys(tmp_path):
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("blender is not installed (apt-get install blender): the Blender example "
                    "is not run")
    script = tmp_path / "key_shapes.py"
    script.write_text(examples()["blender"])
    track = tmp_path / "track.csv"
    rigmap.read_sequence("builtin:performance").write(track)
    env = dict(os.environ, PYTHONPATH=os.path.dirname(rigmap.__file__))
    done = subprocess.run([blender, "-b", "--factory-startup", "--python-use-system-env",
                           "--python-exit-code", "1", "--python", str(script), "--", str(track)],
                          capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "keyed 22 shape keys over 240 frames" in done.stdout


def test_the_maya_snippet_compiles():
    compile(examples()["maya"], "docs/python.md (maya)", "exec")


def test_help_reads_like_the_readme():
    doc = rigmap.__doc__
    for name in ("read_sequence", "suggest", "fit", "load_rig", "evaluate", "solve", "render",
                 "Comparison", "run_job", "InputError"):
        assert name in doc, name
    public = [getattr(rigmap, n) for n in dir(rigmap) if not n.startswith("_")]
    undocumented = [f.__name__ for f in public if callable(f) and not (f.__doc__ or "").strip()]
    assert undocumented == []
