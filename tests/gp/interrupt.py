"""Ctrl-C for the programs a test starts, whatever started the tests."""

import signal


def as_at_a_terminal() -> None:
    """A child's SIGINT as at a terminal (a ``preexec_fn``): a suite started in the
    background of a non-interactive shell (``make test &``) has SIGINT ignored, and its
    children would ignore the Ctrl-C a test sends them."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
