"""Long calls: progress reports, KeyboardInterrupt from the callback, and the GIL released
while the library works (another Python thread keeps running)."""

import threading
import time

import numpy as np
import pytest

import meshcolors as mc
from conftest import COW, DATA

TEXTURE = DATA / "spot" / "cow_texture.png"


@pytest.fixture(scope="module")
def cow():
    return mc.Cage.load(COW)


@pytest.fixture(scope="module")
def torus():
    return mc.Cage.load(DATA / "opensubdiv-shapes" / "catmark_torus.obj")


@pytest.fixture(scope="module")
def displacement(torus):
    return mc.MeshColors.new(torus, resolution=4, fill="noise", channels=1, dtype="f32")


def test_progress_reports_reach_the_total(torus, displacement):
    reports = []
    mc.crackcheck(torus, displacement, 0.01, views=1, size=32,
                  progress=lambda done, total: reports.append((done, total)))
    assert reports and all(0 <= d <= t for d, t in reports)
    assert reports[-1][0] == reports[-1][1]


def test_keyboard_interrupt_from_the_callback_stops_the_call(torus, displacement):
    calls = []

    def interrupt(done, total):
        calls.append(done)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        mc.crackcheck(torus, displacement, 0.01, views=2, size=64, progress=interrupt)
    assert len(calls) == 1  # stopped at the first report


def test_returning_false_cancels_as_keyboard_interrupt(cow):
    with pytest.raises(KeyboardInterrupt, match="returned False"):
        mc.bake(cow, TEXTURE, 4, scheme="none", progress=lambda done, total: False)


def test_an_exception_in_the_callback_is_raised_again(torus):
    def broken(done, total):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        mc.render(mc.MeshColors.new(torus, resolution=2, fill="checker"), width=64, height=64,
                  progress=broken)


def test_progress_must_be_callable(cow):
    with pytest.raises(TypeError, match="progress"):
        mc.bake(cow, TEXTURE, 2, progress=42)


def test_the_gil_is_released_during_a_long_call(torus, displacement):
    ticks = []
    stop = threading.Event()

    def other():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=other)
    thread.start()
    time.sleep(0.05)
    start = time.perf_counter()
    mc.crackcheck(torus, displacement, 0.01, views=1, size=128)
    end = time.perf_counter()
    stop.set()
    thread.join()
    during = [t for t in ticks if start < t < end]
    # Holding the GIL for the whole call would leave no tick inside it.
    assert len(during) >= 5, (len(during), end - start)


def test_evaluate_runs_without_the_gil(cow):
    colors = mc.MeshColors.new(cow, resolution=8, fill="noise", dtype="f32")
    n = 2_000_000
    rng = np.random.default_rng(0)
    face = rng.integers(0, cow.num_faces, n)
    u = rng.random(n) * 0.5
    v = rng.random(n) * 0.5
    ticks = []
    stop = threading.Event()

    def other():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.0005)

    thread = threading.Thread(target=other)
    thread.start()
    time.sleep(0.02)
    start = time.perf_counter()
    colors.evaluate(face, u, v)
    end = time.perf_counter()
    stop.set()
    thread.join()
    assert len([t for t in ticks if start < t < end]) >= 3


def test_set_max_threads_limits_the_loops_and_changes_no_bit(cow):
    default = mc.max_threads()
    assert default >= 1
    try:
        mc.set_max_threads(1)
        assert mc.max_threads() == 1
        one = mc.bake(cow, TEXTURE, 8, scheme="none")
    finally:
        mc.set_max_threads(0)
    assert mc.max_threads() == default
    every = mc.bake(cow, TEXTURE, 8, scheme="none")
    assert np.array_equal(np.asarray(one.colors), np.asarray(every.colors))
    with pytest.raises(ValueError):
        mc.set_max_threads(-1)
