"""No leak over 1,000 calls (100 for renders): resident memory before and after (Linux /proc)."""
import os

import numpy as np
import pytest

import rigmap


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def growth(call, count=1000, warmup=100):
    for _ in range(warmup):  # caches, allocator pools, first-use tables
        call()
    before = rss_bytes()
    for _ in range(count):
        call()
    return rss_bytes() - before


@pytest.fixture(scope="module")
def model(take, examples_csv):
    return rigmap.fit(take, examples_csv)


@pytest.fixture(scope="module")
def small_csv(tmp_path_factory, take):
    path = tmp_path_factory.mktemp("leak") / "take.csv"
    take.write(path)
    return path


def test_no_growth_over_a_thousand_calls(tmp_path, take, model, small_csv):
    character = rigmap.load_rig("builtin:character")
    bad = tmp_path / "bad.csv"
    bad.write_text("a\nx\n")

    def raise_input_error():
        try:
            rigmap.read_sequence(bad)
        except rigmap.InputError:
            pass

    calls = {
        "read_sequence": lambda: rigmap.read_sequence(small_csv).values.sum(),
        "Sequence": lambda: rigmap.Sequence(np.ones((240, 22)), take.channels).values,
        "apply": lambda: model.apply(take),
        "evaluate": lambda: character.evaluate({"smile": 0.5}),
        "InputError": raise_input_error,
    }
    limit = 4 << 20  # 4 MiB: a leak of even 4 KiB a call would show as 4 MB
    grown = {name: growth(call) for name, call in calls.items()}
    assert all(g < limit for g in grown.values()), grown


def test_no_growth_over_a_hundred_renders(take, model):
    # A frame takes tens of milliseconds on llvmpipe, so 100 calls each, not 1,000: what a
    # render allocates (a posed mesh of 12,954 vertices, panel images, a renderer) is far larger
    # than what 2 MiB over 100 calls would let through.
    character = rigmap.load_rig("builtin:character")
    comparison = rigmap.Comparison([("auto", character, model.apply(take))], size=16,
                                   frames=(0, 9))
    grown = {
        "render": growth(lambda: rigmap.render(character, {"smile": 0.5}, size=16), 100, 10),
        "Comparison.render": growth(lambda: comparison.render(5), 100, 10),
    }
    assert all(g < 2 << 20 for g in grown.values()), grown
