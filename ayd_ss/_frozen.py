"""Instances of frozen dataclasses from values that are already checked."""

from __future__ import annotations

__all__ = ["unchecked"]


def unchecked(cls, *values):
    """An instance of the frozen dataclass ``cls`` from its fields' values, in field order,
    without running its ``__init__`` (and so its ``__post_init__`` checks).

    For builders whose values satisfy the checks by construction and that run once per
    call of a fast path (a frozen ``__init__`` sets each field by ``object.__setattr__``:
    about 0.25 us per field). ``cls`` must be a dataclass without ``__slots__``, init-only
    or class variables.

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> @dataclass(frozen=True)
    ... class P:
    ...     x: float
    ...     y: float
    >>> unchecked(P, 1.0, 2.0) == P(1.0, 2.0)
    True
    """
    out = object.__new__(cls)
    out.__dict__.update(zip(cls.__dataclass_fields__, values))
    return out
