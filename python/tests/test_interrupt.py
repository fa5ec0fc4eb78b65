"""Ctrl-C and failing progress callbacks stop a run cleanly."""
import os
import signal
import threading

import pytest

import swelldem
from conftest import SMALL_SCENE

# A run that takes far longer than the interrupt's delay.
LONG_SCENE = dict(SMALL_SCENE, steps=50_000_000)


def test_sigint_raises_keyboard_interrupt():
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            swelldem.simulate(set=LONG_SCENE)
    finally:
        timer.cancel()
    # the module still works afterwards
    assert swelldem.simulate(set=SMALL_SCENE)["summary"]["complete"]


def test_sigint_during_prepare_leaves_no_folder(tmp_path):
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            swelldem.prepare(set=dict(LONG_SCENE, settle_tolerance=1e-30, settle_max_steps=50_000_000),
                             count=1, threads=1, out=tmp_path / "p")
    finally:
        timer.cancel()
    assert list(tmp_path.iterdir()) == []


def test_an_exception_in_progress_stops_the_run():
    class Stop(Exception):
        pass

    def progress(phase, fraction):
        raise Stop(phase)

    with pytest.raises(Stop):
        swelldem.simulate(set=LONG_SCENE, progress=progress)


def test_sigint_during_calibrate_leaves_no_folder(tmp_path):
    # Members whose preparation would run for minutes: the equilibrium under F is never reached.
    # (The quasi-static driver reports once per increment, so a stop asked for during one of its
    # relaxations waits for that relaxation's end, at most qs_max_steps steps.)
    scene = {"n_particles": 24, "width": 4e-3, "settle_tolerance": 1e-30, "settle_max_steps": 50_000_000}
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            swelldem.calibrate(set=scene, members=2, threads=2, force=0.2, tau_h=5, out=tmp_path / "c")
    finally:
        timer.cancel()
    assert list(tmp_path.iterdir()) == []


def test_sigint_during_infer_leaves_no_folder(tmp_path, data):
    # Packings whose preparation would run for minutes (as above): stopped inside it.
    scene = {"n_particles": 24, "width": 4e-3, "settle_tolerance": 1e-30, "settle_max_steps": 50_000_000}
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            swelldem.infer(set=scene, measured=data / "oedometer" / "measured_F0.5N.csv", force=0.2, params="k0",
                           tau_h=5, budget=36, threads=2, out=tmp_path / "i")
    finally:
        timer.cancel()
    assert list(tmp_path.iterdir()) == []
