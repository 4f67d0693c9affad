"""Shared fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt sets
PYTHONPATH to the built module, RIGMAP_EXE to the built command and RIGMAP_SHARED_DATA)."""
import os
import pathlib
import subprocess

import pytest

import rigmap  # noqa: F401  (fails early, naming PYTHONPATH, when the module is not built)

SOURCE_DIR = pathlib.Path(os.environ.get("RIGMAP_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SHARED_DATA = pathlib.Path(os.environ.get("RIGMAP_SHARED_DATA", SOURCE_DIR.parent / "shared" / "data"))


@pytest.fixture(scope="session")
def exe():
    path = os.environ.get("RIGMAP_EXE", str(SOURCE_DIR / "build" / "cli" / "rigmap"))
    if not os.path.exists(path):
        pytest.skip(f"the rigmap command is not built ({path})")
    return path


@pytest.fixture(scope="session")
def cli(exe):
    """Runs `rigmap ARGS...`, asserts it succeeded, returns its stdout."""

    def run(*args, cwd=None):
        done = subprocess.run([exe, "-q", *map(str, args)], capture_output=True, text=True, cwd=cwd)
        assert done.returncode == 0, f"rigmap {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


@pytest.fixture(scope="session")
def shared_data():
    if not (SHARED_DATA / "livelinkface").is_dir():
        pytest.skip(f"no shared data at {SHARED_DATA}")
    return SHARED_DATA


@pytest.fixture(scope="session")
def take():
    """The built-in take (8 s at 30 fps, 22 ARKit channels)."""
    return rigmap.read_sequence("builtin:performance")


@pytest.fixture(scope="session")
def examples_csv(tmp_path_factory, cli):
    """10 suggested frames of the built-in take, posed by the built-in artist (as the CLI)."""
    path = tmp_path_factory.mktemp("examples") / "examples.csv"
    cli("suggest", "--source", "builtin:performance", "-k", 10, "--pose-to", path)
    return path
