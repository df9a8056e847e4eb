"""Numerical options of the comfort kernels: one validated, immutable set, read in one place.

:class:`Policy` holds the thresholds by which the closed-form variance is accepted or
refused (then the robust Gramian + ``expm`` route answers), and the sizes of the
vectorised blocks. :func:`get_options` returns the policy in force; :func:`set_options`
replaces fields of it, either for good or, used as a context manager, for a ``with``
block only (the pattern of ``xarray.set_options`` and ``control.config.defaults``)::

    >>> import ayd_ss.options as opt
    >>> opt.get_options().cond_limit
    100000000.0
    >>> with opt.set_options(cond_limit=0.0):   # every configuration takes the robust route
    ...     opt.get_options().cond_limit
    0.0
    >>> opt.get_options().cond_limit
    100000000.0

The policy is read once per public call (:func:`ayd_ss.nmv`, :func:`ayd_ss.nmv_many`,
:func:`~ayd_ss.comfort.batched.grid_variances`, the sweeps) and passed down, so worker
threads of one call see the policy of the thread that made it. The value is held in a
:class:`contextvars.ContextVar`: a ``with`` block in one thread does not change another
thread's options.
"""

from __future__ import annotations

import contextvars
import dataclasses
import math
import warnings
from dataclasses import dataclass

__all__ = ["Policy", "DEFAULT_POLICY", "get_options", "set_options", "reset_options"]


@dataclass(frozen=True)
class Policy:
    """The numerical thresholds and block sizes of the exact-delay variance.

    Attributes
    ----------
    cond_limit : float
        Largest 1-norm condition number ``||V|| ||V^-1||`` of a vehicle's eigenvector
        matrix accepted by the closed form (0 refuses every configuration).
    pole_sep : float
        Relative distance below which a vehicle pole is too close to a weighting pole,
        or the two track-filter poles to each other, for the residue form: its error
        grows like ``eps / sep^2`` (measured 1e-12 at 1e-3, 2e-11 at 1e-4).
    track_pole_sep : float
        Relative distance below which a track-filter pole is too close to a path pole.
        Looser than ``pole_sep`` by measurement: over the 121 of 60,000 random
        configurations with a separation in [2e-4, 1e-3] (the pole ``V Omega_r`` meets a
        slow real Maxwell pole), the closed form's largest relative error against the
        Gramian route was 5.4e-11.
    accuracy_limit : float
        Largest error estimate (relative, of a variance) of an exact-method result that is
        returned; above it the result is refused (:class:`~ayd_ss.NumericalAccuracyError`).
        The estimate is an upper bound with a margin (:func:`ayd_ss.comfort.closed_form.
        error_estimate`); ``inf`` turns the refusal off.
    chunk : int
        Configurations per vectorised block of :func:`ayd_ss.nmv_many`. The default keeps
        each block's largest complex temporaries at 1-3 MB with the reference vehicle: blocks of
        512 or 1024 measured 24-32 % slower on one core (each fresh temporary above the
        allocator's threshold is mapped and page-faulted anew, and misses the cache).
        Results agree between block sizes to rounding (about 1e-14 relative).
    grid_points : int
        (configuration, speed) points per vectorised block of the design grid (the same
        reasoning: 8192 measured about 25 % slower than the default).
    """

    cond_limit: float = 1e8
    pole_sep: float = 1e-3
    track_pole_sep: float = 2e-4
    accuracy_limit: float = 1e-3
    chunk: int = 256
    grid_points: int = 4096

    def __post_init__(self) -> None:
        for name in ("cond_limit", "pole_sep", "track_pole_sep", "accuracy_limit"):
            value = getattr(self, name)
            finite = name != "accuracy_limit"  # inf: no refusal
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not (value >= 0 and (math.isfinite(value) or not finite)) \
                    or (not finite and value == 0):
                expected = "a finite number >= 0" if finite else "a number > 0 (inf allowed)"
                raise ValueError(f"{name}={value!r} is not allowed: expected {expected}")
            object.__setattr__(self, name, float(value))
        for name in ("chunk", "grid_points"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"{name}={value!r} is not allowed: expected an integer >= 1")


DEFAULT_POLICY = Policy()
"""The library's defaults."""

_CURRENT: contextvars.ContextVar[Policy] = contextvars.ContextVar("ayd_ss_options",
                                                                  default=DEFAULT_POLICY)
_FIELDS = tuple(f.name for f in dataclasses.fields(Policy))


def get_options() -> Policy:
    """The :class:`Policy` in force in this thread (or context).

    Examples
    --------
    >>> from ayd_ss.options import get_options
    >>> get_options().track_pole_sep
    0.0002
    """
    return _CURRENT.get()


class set_options:  # noqa: N801 - a function-like context manager, as xarray.set_options
    """Replace fields of the policy in force; as a context manager, for the block only.

    Parameters
    ----------
    **changes
        Fields of :class:`Policy` and their new values (validated).

    Raises
    ------
    ValueError
        For an unknown name or a value out of range (nothing is changed then).

    Examples
    --------
    >>> from ayd_ss.options import get_options, set_options
    >>> with set_options(chunk=64, pole_sep=2e-3):
    ...     get_options().chunk, get_options().pole_sep
    (64, 0.002)
    >>> get_options().chunk
    256
    """

    def __init__(self, **changes) -> None:
        if "stiff_rate" in changes:  # the former stiffness flag: the error estimate decides
            changes.pop("stiff_rate")
            warnings.warn("set_options(stiff_rate=...) is deprecated and has no effect: the "
                          "exact method's own error estimate (accuracy_limit) decides",
                          DeprecationWarning, stacklevel=2)
        for name in changes:
            if name not in _FIELDS:
                raise ValueError(f"option {name!r} is not allowed: expected one of "
                                 f"{', '.join(map(repr, _FIELDS))}")
        policy = dataclasses.replace(_CURRENT.get(), **changes)
        self.policy = policy
        self._token = _CURRENT.set(policy)

    def __enter__(self) -> Policy:
        return self.policy

    def __exit__(self, *exc) -> None:
        _CURRENT.reset(self._token)


def reset_options() -> None:
    """Back to :data:`DEFAULT_POLICY` in this thread (or context)."""
    _CURRENT.set(DEFAULT_POLICY)
