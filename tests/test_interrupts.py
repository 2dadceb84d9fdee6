"""Signals at safe points: an interrupt that lands inside a weakref callback is neither printed nor lost."""

from __future__ import annotations

import gc
import os
import signal
import sys
import weakref

import pytest

from auvtrack.simulation import interrupts


class _Thing:
    pass


def _signal_inside_a_weakref_callback(signum: int) -> None:
    """Deliver ``signum`` while Python runs a weakref callback (where it cannot propagate an exception)."""
    thing = _Thing()

    def callback(_ref):
        os.kill(os.getpid(), signum)
        for _ in range(1000):  # bytecode after the kill: the handler runs here, inside the callback
            pass

    ref = weakref.ref(thing, callback)
    del thing
    gc.collect()
    assert ref() is None


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_an_interrupt_raised_inside_a_weakref_callback_is_not_printed_and_the_next_checkpoint_acts(
        monkeypatch, signum):
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", seen.append)  # stands for Python's printing hook
    with interrupts.deferred_signals():
        with interrupts.abandonable():  # a signal raises at once: the picture case
            _signal_inside_a_weakref_callback(signum)
        assert seen == []  # nothing reached the printing hook
        assert interrupts.pending() == signum
        with pytest.raises(interrupts.Interrupted) as caught:
            interrupts.checkpoint()
        assert caught.value.signum == signum
    assert sys.unraisablehook == seen.append  # the hook it replaced is back


def test_other_unraisable_exceptions_still_reach_the_hook_it_replaced(monkeypatch):
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", seen.append)

    class Broken:
        def __del__(self):
            raise ValueError("a finaliser's own error")

    with interrupts.deferred_signals():
        Broken()
        gc.collect()
    assert [type(u.exc_value) for u in seen] == [ValueError]


def test_a_second_signal_inside_a_callback_is_kept_for_the_checkpoint(monkeypatch):
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", seen.append)
    with interrupts.deferred_signals():
        os.kill(os.getpid(), signal.SIGINT)  # the first: only recorded
        for _ in range(1000):
            pass
        assert interrupts.pending() == signal.SIGINT
        _signal_inside_a_weakref_callback(signal.SIGTERM)  # the second raises at once, in the callback
        assert seen == []
        with pytest.raises(interrupts.Interrupted):
            interrupts.checkpoint()
