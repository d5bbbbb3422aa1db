"""The tool's exceptions, under one base, so that the command line tells a problem the user
can fix (exit 1 or 2, a message) from a fault of the tool (exit 3, "internal error").

A user's mistake in a description is never an exception: it is a Diagnostic. These are for
the rest: how the tool was called, where it may write, a file it cannot read.
"""

from __future__ import annotations


class MulinexError(Exception):
    """Base of every exception the tool raises on purpose."""


class UsageError(MulinexError):
    """A problem with how the tool was called (exit code 2), not with a description."""
