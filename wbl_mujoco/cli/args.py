"""Argument types shared by the subcommands (argparse turns their errors into exit code 2)."""

from __future__ import annotations

import argparse


def levels(text: str) -> int:
    """``--levels N``: keyframe levels per axis, 1..MAX_LEVELS."""
    from wbl_mujoco.spec.wbl import MAX_LEVELS

    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 1 <= n <= MAX_LEVELS:
        raise argparse.ArgumentTypeError(f"must be in 1..{MAX_LEVELS}, got {n}")
    return n
