"""run_job: a job file run as `rigmap run` runs it, with a progress callback."""
import json

import pytest

import rigmap

JOB = {
    "version": 1,
    "source": {"sequence": "builtin:performance", "rig": "builtin:actor"},
    "character": "builtin:character",
    "examples": {"suggest": 8, "artist": "builtin:artist"},
    "methods": ["rls-none-linear", {"name": "auto", "caption": "default"}],
    "outputs": {"video": "", "frames": "frames", "sheet": "", "tracks": "tracks",
                "models": "models"},
    "render": {"size": [48, 48], "frames": "0-5"},
}


@pytest.fixture()
def job(tmp_path):
    path = tmp_path / "job.json"
    path.write_text(json.dumps(JOB))
    return path


def test_run_job_writes_what_rigmap_run_writes(tmp_path, cli, job):
    calls = []
    rigmap.run_job(job, tmp_path / "py", progress=lambda stage, done, total: calls.append(
        (stage, done, total)))
    assert calls[:2] == [("fit", 1, 2), ("fit", 2, 2)]
    assert [c for c in calls if c[0] == "render"][-1] == ("render", 6, 6)
    cli("run", job, "-o", tmp_path / "cli")
    for name in ["examples.csv", "tracks/rls-none-linear.csv", "tracks/auto.csv",
                 "tracks/auto.anim", "models/auto.json", "frames/frame_00000.png",
                 "frames/frame_00005.png"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert json.loads((tmp_path / "py" / "manifest.json").read_text())["stage"] == "all"


def test_raising_from_progress_stops_the_job(tmp_path, job):
    def stop(stage, done, total):
        if stage == "render":
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        rigmap.run_job(job, tmp_path / "out", progress=stop)
    assert (tmp_path / "out" / "tracks" / "auto.csv").exists()
    assert not (tmp_path / "out" / "manifest.json").exists()


def test_a_bad_job_lists_its_problems(tmp_path):
    bad = dict(JOB, methods=["svm-lle-rbf"])
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(rigmap.InputError, match="svm-lle-rbf"):
        rigmap.run_job(path, tmp_path / "out")
