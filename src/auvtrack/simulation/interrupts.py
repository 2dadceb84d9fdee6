"""Ctrl-C and SIGTERM at safe points only.

Python's default SIGINT handler raises KeyboardInterrupt at whatever bytecode is
running, which can be inside a weakref callback or a finaliser, where Python
swallows it ("Exception ignored ... KeyboardInterrupt") and the run goes on. Under
:func:`deferred_signals`, a signal only records itself; the work loops (each
integrator step, each block of samples, each output file, each video frame) call
:func:`checkpoint`, which raises :class:`Interrupted` there. A second signal while
the first is still pending raises at once (a user who insists is not made to wait).

An :class:`Interrupted` raised at once (a second signal, or within :func:`abandonable`) can still land in
a weakref callback or a finaliser. Python does not propagate it from there: it hands it to
``sys.unraisablehook``, whose default prints "Exception ignored in ..." with a traceback. While the
handler is installed, that hook drops :class:`Interrupted` silently (the signal stays pending, so the
next :func:`checkpoint` acts on it) and passes everything else on to the hook it replaced.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Iterator

__all__ = ["Interrupted", "checkpoint", "deferred_signals", "pending", "consume", "received", "exit_status",
           "install_early", "abandonable"]

_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_pending: list[int] = []  # received and not yet acted on
_received: list[int] = []  # every signal received within deferred_signals
_abandon: list[bool] = []  # within abandonable(): a signal raises at once


class Interrupted(KeyboardInterrupt):
    """Raised at a safe point after SIGINT (Ctrl-C) or SIGTERM.

    Parameters
    ----------
    signum : int
        The signal received.
    """

    def __init__(self, signum: int = signal.SIGINT):
        self.signum = signum
        super().__init__(signal.Signals(signum).name)


def _handler(signum, frame) -> None:
    _received.append(signum)
    if _pending:
        raise Interrupted(signum)
    _pending.append(signum)
    if _abandon:  # work that may be dropped whole (a picture drawn into a temporary file): stop it now
        raise Interrupted(signum)


_previous_unraisable = [sys.__unraisablehook__]  # the hook _quiet_unraisable replaced


def _quiet_unraisable(unraisable) -> None:
    """``sys.unraisablehook``: an :class:`Interrupted` swallowed by a callback is not news; the rest is passed on."""
    if isinstance(unraisable.exc_value, Interrupted):
        if not _pending:  # keep it for the next checkpoint
            _pending.append(unraisable.exc_value.signum)
        return
    _previous_unraisable[0](unraisable)


def _quieten_unraisable() -> None:
    """Install :func:`_quiet_unraisable`, remembering the hook it replaces."""
    if sys.unraisablehook is not _quiet_unraisable:
        _previous_unraisable[0] = sys.unraisablehook
        sys.unraisablehook = _quiet_unraisable


def checkpoint() -> None:
    """Raise :class:`Interrupted` if a signal arrived since the last :func:`consume`."""
    if _pending:
        raise Interrupted(_pending[0])


def pending() -> int | None:
    """The signal waiting to be acted on, or None."""
    return _pending[0] if _pending else None


def consume() -> int | None:
    """Forget the pending signal (it has been acted on) and return it."""
    signum = pending()
    _pending.clear()
    return signum


def received() -> int | None:
    """The first signal received within :func:`deferred_signals` (acted on or not), or None."""
    return _received[0] if _received else None


def exit_status(signum: int) -> int:
    """The shell's convention: 128 + signal number (130 for SIGINT, 143 for SIGTERM)."""
    return 128 + int(signum)


def install_early() -> None:
    """Record SIGINT and SIGTERM from now on (the program's entry point, before its imports).

    :func:`deferred_signals` then keeps what was recorded, and the command
    acts on it at its first safe point.
    """
    for s in _SIGNALS:
        signal.signal(s, _handler)
    _quieten_unraisable()


@contextlib.contextmanager
def deferred_signals() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM are recorded, and acted on at :func:`checkpoint`.

    Outside the main thread (where handlers cannot be installed) it does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _handler) for s in _SIGNALS}
    previous_hook = sys.unraisablehook
    if any(h is not _handler for h in previous.values()):  # not installed early: start afresh
        _pending.clear()
        _received.clear()
    _quieten_unraisable()
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if previous_hook is not _quiet_unraisable:
            sys.unraisablehook = previous_hook
        _pending.clear()
        _received.clear()


@contextlib.contextmanager
def abandonable() -> Iterator[None]:
    """Within the block a signal raises :class:`Interrupted` at once instead of waiting for a checkpoint.

    For work that is dropped whole when interrupted and holds no state anyone reads after (drawing a
    picture into its temporary file: a figure of 20,000 samples takes seconds without a checkpoint).
    The signal stays pending, so if a library swallows the exception the next checkpoint still acts.
    """
    _abandon.append(True)
    try:
        yield
    finally:
        _abandon.pop()
