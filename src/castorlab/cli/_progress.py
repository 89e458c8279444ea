"""A dependency-free progress bar on standard error for long CLI work."""

from __future__ import annotations

import sys
import time

__all__ = ["Progress"]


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
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()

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
            bar = "#" * int(30 * fraction)
            eta = max(expected - elapsed, 0.0)
            self.stream.write(f"\r{self.label} [{bar:<30}] {100 * fraction:5.1f}% "
                              f"{self.done}/{self.total}, {eta:4.0f} s left")
            self.stream.flush()
        elif int(10 * fraction) > self.last_decile:
            self.last_decile = int(10 * fraction)
            self.stream.write(f"{self.label}: {100 * fraction:.0f}% ({self.done}/{self.total})\n")

    def close(self) -> None:
        """End the terminal line, if a bar was drawn."""
        if self.shown and self.tty:
            self.stream.write("\n")
