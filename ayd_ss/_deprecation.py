"""Renamed keyword arguments: the old name keeps working for a release, with a warning.

:func:`renamed_keywords` is the one way a public function renames a keyword
(``nmv_many(workers=2)`` -> ``nmv_many(jobs=2)``); :func:`warn_renamed` words the
``DeprecationWarning`` for it and for the renames that also change the unit (a speed in
m/s that became ``speed_kmh``), which convert the value themselves.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from typing import TypeVar

__all__ = ["renamed_keywords", "warn_renamed"]

F = TypeVar("F", bound=Callable)


def warn_renamed(owner: str, old: str, new: str, *, note: str = "", stacklevel: int = 3) -> None:
    """Warn that ``owner(old=...)`` is deprecated in favour of ``owner(new=...)``.

    Parameters
    ----------
    owner : str
        The function or method, as users call it (``"nmv_many"``,
        ``"LateralVehicle.system"``).
    old, new : str
        The former and the current keyword.
    note : str
        Appended to the message (e.g. a change of unit).
    stacklevel : int
        Of :func:`warnings.warn`; the default 3 points at the caller of the function that
        calls this one.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     warn_renamed("nmv_many", "workers", "jobs")
    >>> str(w[0].message)
    'nmv_many(workers=...) is deprecated and will be removed: use nmv_many(jobs=...)'
    """
    msg = f"{owner}({old}=...) is deprecated and will be removed: use {owner}({new}=...)"
    warnings.warn(msg + (f" {note}" if note else ""), DeprecationWarning,
                  stacklevel=stacklevel)


def renamed_keywords(owner: str | None = None, **renames: str) -> Callable[[F], F]:
    """Decorator: each keyword ``old`` of ``renames`` (``old="new"``) is still accepted,
    warns (:func:`warn_renamed`) and is passed on as ``new``.

    Giving both names is refused (``ValueError`` naming them). The decorated function's
    signature (``help``, ``inspect.signature``) shows the new names only.

    Parameters
    ----------
    owner : str, optional
        The name in the warning (default: the function's ``__qualname__``).
    **renames : str
        ``old="new"`` pairs.

    Examples
    --------
    >>> @renamed_keywords(workers="jobs")
    ... def run(n, *, jobs=1):
    ...     return n * jobs
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     run(3, workers=2)
    6
    >>> w[0].category.__name__
    'DeprecationWarning'
    """

    def decorate(func: F) -> F:
        name = owner or func.__qualname__

        @functools.wraps(func)
        def wrapper(*args, **kwargs):
            for old, new in renames.items():
                if old in kwargs:
                    if new in kwargs:
                        raise ValueError(f"{old}={kwargs[old]!r} is not allowed together "
                                         f"with {new}={kwargs[new]!r}: expected {new} only "
                                         f"({old} is its former name)")
                    warn_renamed(name, old, new)
                    kwargs[new] = kwargs.pop(old)
            return func(*args, **kwargs)

        return wrapper  # type: ignore[return-value]

    return decorate
