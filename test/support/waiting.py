"""Waiting on a process's text output in the multi-process tests."""

from __future__ import annotations

import re
import time


def wait_text(read, pattern: str, proc, timeout_s: float) -> re.Match:
    """The first match of ``pattern`` in ``read()`` (polled every 0.2 s) within timeout_s, or an
    AssertionError with the last of the text; gives up early when ``proc`` has exited."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        m = re.search(pattern, read())
        if m:
            return m
        if proc.poll() is not None:
            break
        time.sleep(0.2)
    raise AssertionError(f"{pattern!r} not seen:\n{read()[-3000:]}")
