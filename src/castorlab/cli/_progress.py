"""Dependency-free progress on standard error for long CLI work.

On a terminal a bar is redrawn on one line, with the share done and the time left (coloured
unless ``NO_COLOR`` is set or ``TERM=dumb``); anywhere else (a pipe, a file, a test) progress is
plain lines of text. :class:`Progress` counts items of work; :class:`Activity` is for work that
cannot be counted (a CAD export, a solver run, the report): its bar follows the time the work
usually takes, and it says how long it took.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from typing import Literal

__all__ = ["Progress", "Activity", "is_terminal", "colour"]


def is_terminal(stream) -> bool:
    """Whether ``stream`` is an interactive terminal (progress bars are drawn only there).

    Parameters
    ----------
    stream : io.TextIOBase
        The stream progress goes to.

    Returns
    -------
    bool
        True for a terminal.
    """
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def colour(text: str, code: str, stream) -> str:
    """``text`` in an ANSI colour on a colour terminal, else unchanged.

    Parameters
    ----------
    text : str
        What to colour.
    code : str
        ANSI SGR code, e.g. ``'36'`` (cyan), ``'32'`` (green), ``'33'`` (yellow).
    stream : io.TextIOBase
        The stream it is written to.

    Returns
    -------
    str
        The text, coloured only when ``stream`` is a terminal, ``NO_COLOR`` is unset and
        ``TERM`` is not ``dumb``.
    """
    if not is_terminal(stream) or os.environ.get("NO_COLOR") or os.environ.get("TERM") == "dumb":
        return text
    return f"\033[{code}m{text}\033[0m"


def _bar(fraction: float, stream, width: int = 30) -> str:
    filled = int(width * min(max(fraction, 0.0), 1.0))
    return "[" + colour("#" * filled, "36", stream) + " " * (width - filled) + "]"


def _eta(seconds: float) -> str:
    seconds = max(seconds, 0.0)
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.0f} min"


class Progress:
    """Reports progress once the work is expected to take more than ``threshold`` seconds.

    On a terminal it redraws one line; elsewhere it prints a line every 10 %.

    Parameters
    ----------
    total : int
        Number of items of work (a count).
    label : str
        Shown before the bar.
    threshold : float, s, optional
        Expected duration below which nothing is shown (default 1).
    stream : io.TextIOBase, optional
        Where to write (default standard error).

    Attributes
    ----------
    done : int
        Items done so far (a count).
    """

    def __init__(self, total: int, label: str, threshold: float = 1.0, stream=None):
        self.total, self.label, self.threshold = max(int(total), 1), label, threshold
        self.stream = stream or sys.stderr
        self.start = time.perf_counter()
        self.done = 0
        self.shown = False
        self.last_decile = -1
        self.tty = is_terminal(self.stream)

    def update(self, count: int) -> None:
        """Count ``count`` more items done and redraw.

        Parameters
        ----------
        count : int
            Items just finished (a count).
        """
        self.done += count
        elapsed = time.perf_counter() - self.start
        expected = elapsed * self.total / max(self.done, 1)
        if not self.shown and expected < self.threshold:
            return
        self.shown = True
        fraction = self.done / self.total
        if self.tty:
            self.stream.write(
                f"\r{self.label} {_bar(fraction, self.stream)} {100 * fraction:5.1f}% "
                f"{self.done}/{self.total}, {_eta(expected - elapsed)} left\033[K"
            )
            self.stream.flush()
        elif int(10 * fraction) > self.last_decile:
            self.last_decile = int(10 * fraction)
            self.stream.write(f"{self.label}: {100 * fraction:.0f}% ({self.done}/{self.total})\n")

    def close(self) -> None:
        """End the terminal line, if a bar was drawn."""
        if self.shown and self.tty:
            self.stream.write("\n")


class Activity:
    """Progress of work that cannot be counted: ``with Activity(label, expected=5.0) as activity:``.

    On a terminal a background thread redraws ``label [####   ] 40% about 3 s left`` (the share
    is the elapsed time over ``expected``, held below 100 % until the work ends; past the
    expected time it says how long it has been running). Elsewhere it writes one line,
    ``label ... done in 4.2 s``, when the work ends. Work that fails writes nothing (its error is
    the one line); on a terminal nothing is drawn for work that ends within ``threshold``.

    Parameters
    ----------
    label : str
        What is being done, e.g. ``'castorlab wedge: building the solid'``.
    expected : float, s
        How long the work usually takes (from a measured run).
    stream : io.TextIOBase, optional
        Where to write (default standard error).
    threshold : float, s, optional
        On a terminal, nothing is drawn before this much time has passed (default 0.5, or the
        environment variable ``CASTORLAB_PROGRESS_AFTER``).
    quiet : bool, optional
        Write nothing on a non-terminal stream (default False).

    Attributes
    ----------
    elapsed : float, s
        Time since the start, as of the end of the work (or now, while it runs).
    """

    def __init__(self, label: str, expected: float, stream=None, threshold: float | None = None, quiet: bool = False):
        if threshold is None:
            # CASTORLAB_PROGRESS_AFTER (s) lets a test see the bar of work that is fast on its machine
            threshold = float(os.environ.get("CASTORLAB_PROGRESS_AFTER", "0.5"))
        self.label, self.expected = label, max(float(expected), 1e-3)
        self.stream = stream if stream is not None else sys.stderr
        self.threshold, self.quiet = threshold, quiet
        self.tty = is_terminal(self.stream)
        self.start = time.perf_counter()
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None
        self._drawn = False
        self._ended: float | None = None

    @property
    def elapsed(self) -> float:
        """Seconds since the start (frozen at the end)."""
        return (self._ended if self._ended is not None else time.perf_counter()) - self.start

    def __enter__(self) -> Activity:
        from ._units import flush_warnings

        if self.tty:  # a person watching sees a warning before the long run; a pipe gets it with the outcome,
            flush_warnings(self.stream)  # so that an error stays one line (warning included)
        self.start = time.perf_counter()
        if self.tty:
            self._thread = threading.Thread(target=self._run, name="castorlab-progress", daemon=True)
            self._thread.start()
        return self

    def _line(self) -> str:
        elapsed = self.elapsed
        if elapsed <= self.expected:
            fraction = min(elapsed / self.expected, 0.99)
            tail = f"{100 * fraction:3.0f}% about {_eta(self.expected - elapsed)} left"
        else:
            fraction = 0.99
            tail = f"running {_eta(elapsed)}, longer than the usual {_eta(self.expected)}"
        return f"\r{self.label} {_bar(fraction, self.stream)} {tail}\033[K"

    def _run(self) -> None:
        while True:
            if self.elapsed >= self.threshold:  # a threshold of 0 draws at once, before the first wait
                with self._lock:
                    self.stream.write(self._line())
                    self.stream.flush()
                    self._drawn = True
            if self._stop.wait(0.2):
                return

    def say(self, message: str) -> None:
        """Write a line of news above the bar (a plain line elsewhere).

        Parameters
        ----------
        message : str
            The line, without a newline.
        """
        with self._lock:
            if self.tty and self._drawn:
                self.stream.write("\r\033[K")
            self.stream.write(message + "\n")
            if self.tty and self._drawn:
                self.stream.write(self._line())
            self.stream.flush()

    def __exit__(self, kind, value, traceback) -> Literal[False]:
        self._ended = time.perf_counter()
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        with self._lock:
            if self.tty and self._drawn:
                if kind is None:
                    self.stream.write(
                        f"\r{self.label} ... {colour('done', '32', self.stream)} in {self.elapsed:.2f} s\033[K\n"
                    )
                else:  # clear the bar: the error that follows is the one line
                    self.stream.write("\r\033[K")
            elif not self.tty and not self.quiet and kind is None:
                self.stream.write(f"{self.label} ... done in {self.elapsed:.2f} s\n")
            self.stream.flush()
        return False
