"""The published job schema (docs/job.schema.json) against every job in the manual and the tests,
and against rigmap itself: what the schema refuses, `rigmap run` refuses with exit 2 naming the
key's path, before any work."""
import copy
import json
import pathlib
import re
import subprocess

import jsonschema  # Debian's python3-jsonschema (make test installs it)
import pytest

from conftest import SOURCE_DIR

SCHEMA = json.loads((SOURCE_DIR / "docs" / "job.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def manual_jobs():
    """Every ```json block of docs/*.md that is a job or a fragment of one ("outputs": {...})."""
    found = []
    for page in sorted((SOURCE_DIR / "docs").glob("*.md")):
        for n, block in enumerate(re.findall(r"```json\n(.*?)```", page.read_text(), re.S)):
            text = block.strip()
            job = json.loads("{" + text + "}" if text.startswith('"') else text)
            if "format" in job:  # a rig description (docs/rigs.md), not a job
                continue
            found.append((f"{page.name}#{n}", job))
    return found


def test_file_jobs():
    """Job files of the tests (the fuzz seeds are well-formed jobs)."""
    files = sorted((SOURCE_DIR / "tests" / "fuzz" / "corpus" / "job").glob("*.json"))
    assert len(files) >= 2
    for path in files:
        errors = [e.message for e in VALIDATOR.iter_errors(json.loads(path.read_text()))]
        assert errors == [], f"{path.name}: {errors}"


def test_the_schema_is_a_valid_schema():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.mark.parametrize("name,job", manual_jobs(), ids=[n for n, _ in manual_jobs()])
def test_every_job_in_the_manual_is_valid(name, job):
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in VALIDATOR.iter_errors(job)]
    assert errors == [], f"{name}: {errors}"


def test_the_manual_has_jobs():
    assert len(manual_jobs()) >= 3


BASE = {
    "version": 1,
    "source": {"sequence": "builtin:performance", "rig": "builtin:actor"},
    "character": "builtin:character",
    "examples": {"suggest": 6, "artist": "builtin:artist"},
    "methods": ["rls-none-linear", {"name": "auto", "caption": "auto", "options": {"smooth": 0}}],
    "outputs": {"video": "", "frames": "", "sheet": "", "figure": {"png": "f.png"}},
    "render": {"size": [32, 32], "view": "front", "slate": {"shot": "a"}, "burnins": True},
}

# (what to change, the path rigmap names, what it says)
BAD = [
    (lambda j: j.update(colour="blue"), "colour: unknown key"),
    (lambda j: j["source"].update(sequnce="x.csv"), "source.sequnce: unknown key"),
    (lambda j: j["examples"].update(count=3), "examples.count: unknown key"),
    (lambda j: j["methods"][1].update(smoth=0.5), "methods[1].smoth: unknown key"),
    (lambda j: j["methods"][1]["options"].update(alfa=1), "methods[1].options.alfa: unknown option"),
    (lambda j: j["methods"][1]["options"].update(neighbors=1.5), "methods[1].options.neighbors: expected an integer"),
    (lambda j: j["methods"][1]["options"].update(gamma="wide"), "methods[1].options.gamma: expected a number > 0"),
    (lambda j: j["methods"][1]["options"].update(smooth=-1), "methods[1].options.smooth: expected seconds >= 0"),
    (lambda j: j["methods"].append("magic-none-rbf"), "methods[2].name: 'magic-none-rbf'"),
    (lambda j: j["outputs"].update(vidoe="a.mp4"), "outputs.vidoe: unknown key"),
    (lambda j: j["outputs"]["figure"].update(pngg="a.png"), "outputs.figure.pngg: unknown key"),
    (lambda j: j["render"].update(szie=3), "render.szie: unknown key"),
    (lambda j: j["render"].update(crf=1.5), "render.crf: expected an integer"),
    (lambda j: j["render"].update(view="sideways"), "render.view:"),
    (lambda j: j["render"].update(gl="vulkan"), "render.gl: 'vulkan'"),
    (lambda j: j["render"]["slate"].update(shoot="a"), "render.slate.shoot: unknown key"),
    (lambda j: j.update(check={"expected": ".", "failpercentage": 1}), "check.failpercentage: unknown key"),
]


def run_job(exe, tmp_path, job):
    path = tmp_path / "job.json"
    path.write_text(json.dumps(job))
    out = tmp_path / "out"
    done = subprocess.run([exe, "run", str(path), "-o", str(out), "--stage", "fit"],
                          capture_output=True, text=True)
    return done, out


def test_the_base_job_is_valid_and_rigmap_runs_it(exe, tmp_path):
    assert [e.message for e in VALIDATOR.iter_errors(BASE)] == []
    done, out = run_job(exe, tmp_path, BASE)
    assert done.returncode == 0, done.stderr
    assert (out / "tracks" / "auto.csv").exists()


@pytest.mark.parametrize("change,said", BAD, ids=[s.split(":")[0] for _, s in BAD])
def test_what_the_schema_refuses_rigmap_refuses_naming_the_key(exe, tmp_path, change, said):
    job = copy.deepcopy(BASE)
    change(job)
    assert list(VALIDATOR.iter_errors(job)), f"the schema accepts what rigmap refuses ({said})"
    done, out = run_job(exe, tmp_path, job)
    assert done.returncode == 2, done.stdout + done.stderr
    assert said in done.stderr, done.stderr
    assert not (out / "tracks").exists(), "work started before the job was refused"
