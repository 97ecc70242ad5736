"""The progress display of `pnc analyse`, on stderr, drawn with tqdm.

Every phase reports through one callable, `progress(event)`, with the event
keys every engine reports (pnc.analysis.engines): `engine`, `phase` ("invariants",
"explore", "liveness", "coverability", "timed", "symbolic", ...), and for
counted phases `states`, `level`, `frontier`, `max_states`.  The explorer
calls it after every chunk, so the display moves within a BFS level; a
counted phase shows its share of --max-states.  Nothing at all is written
when stderr is not a terminal (CI logs, pipes) or with --no-progress, and
each scope's bar is erased when the scope is done, so the report that
follows is all that stays on the screen.
"""

from __future__ import annotations

import sys
from typing import Callable


def silent(event: dict) -> None:
    """A progress callable that shows nothing."""


class Progress:
    """A callable for `progress(event)` that draws one scope's bar."""

    def __init__(self, label: str, max_states: int | None = None, stream=None):
        self.label, self.max_states = label, max_states
        self.stream = stream if stream is not None else sys.stderr
        self.bar = None
        self.phase = None

    def __call__(self, event: dict) -> None:
        from tqdm import tqdm

        phase = event.get("phase", "explore")
        engine = event.get("engine")
        if self.bar is None:
            total = event.get("max_states", self.max_states)
            self.bar = tqdm(total=total, file=self.stream, desc=self._describe(phase, engine), unit=" states",
                            unit_scale=True, leave=False, dynamic_ncols=True, mininterval=0.2,
                            bar_format="{desc} |{bar:20}| {percentage:3.0f}% of --max-states{postfix} "
                                       "[{elapsed}, {rate_fmt}]")
        if phase != self.phase:
            self.phase = phase
            self.bar.set_description_str(self._describe(phase, engine), refresh=False)
        if "states" in event:
            self.bar.n = min(int(event["states"]), self.bar.total or int(event["states"]))
        words = [f"{event['states']:,} states"] if "states" in event else []
        words += [f"{k} {event[k]:,}" for k in ("level", "frontier") if k in event]
        self.bar.set_postfix_str(", ".join(words), refresh=False)  # tqdm writes the leading ", "
        self.bar.refresh()

    def _describe(self, phase: str, engine: str | None) -> str:
        return f"{self.label}: {phase}" + (f" ({engine})" if engine else "")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def progress_for(enabled: bool | Callable, label: str, max_states: int | None = None, stream=None):
    """The callable a scope reports to: the caller's own, a terminal's bar, or `silent`."""
    if callable(enabled):
        return enabled
    stream = stream if stream is not None else sys.stderr
    if not enabled or not getattr(stream, "isatty", lambda: False)():
        return silent
    return Progress(label, max_states, stream)
