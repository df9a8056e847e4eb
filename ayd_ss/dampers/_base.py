"""The constitutive-law protocol shared by every connection element.

A constitutive law is a causal LTI map from an element's elongation to its axial
force (tension positive), ``F(s) = Z(s) delta(s)``. As a subsystem it is a
continuous-time :class:`control.StateSpace` with

* inputs ``("delta", "delta_dot")``: elongation (m) and elongation rate (m/s),
* output ``("F",)``: axial force (N),
* any number of internal states (their names are kept, prefixed by the element name),
* every eigenvalue of ``A`` strictly in the left half-plane.

The rate input lets improper laws such as Kelvin-Voigt (``Z = k + c s``) be written
as a proper system: ``F = [k, c] [delta, delta_dot]^T``. Its dynamic stiffness is
``Z(s) = C (sI - A)^-1 (B_delta + s B_rate) + D_delta + s D_rate``.

Anything that follows this convention can be the anti-yaw damper: a
:class:`DamperModel` subclass or a raw ``control.StateSpace`` with these signal names.
"""

from __future__ import annotations

import abc
import math
import warnings
from contextvars import ContextVar
from dataclasses import asdict, dataclass, fields
from functools import lru_cache
from typing import Any, ClassVar, NamedTuple

import control as ct
import numpy as np

from .._validation import check_stable

__all__ = [
    "LAW_INPUTS",
    "LAW_OUTPUTS",
    "DamperModel",
    "law_statespace",
    "LawMatrices",
    "law_matrices",
    "law_dynamic_stiffness",
    "PassivityWarning",
    "warn_if_not_passive",
]

LAW_INPUTS = ("delta", "delta_dot")
LAW_OUTPUTS = ("F",)


class PassivityWarning(UserWarning):
    """A damper model used in the vehicle is not passive (it can deliver net energy).

    See :func:`ayd_ss.dampers.is_passive` for the criterion.
    """


@dataclass(frozen=True)
class DamperModel(abc.ABC):
    """Base class of constitutive laws.

    A subclass is a frozen dataclass of its parameters (SI units) that implements
    :meth:`statespace` and, in closed form, :meth:`dynamic_stiffness`. Everything else
    (validation of the signal convention, use in the vehicle, passivity checks,
    serialisation) works on that surface.
    """

    kind: ClassVar[str] = ""
    """Short registry name, e.g. ``"maxwell"`` (used by the CLI and JSON files)."""

    passive_by_construction: ClassVar[bool] = False
    """``True`` on a class whose laws are networks of springs, dampers and inerters with
    non-negative parameters, hence passive for every valid parameter set: the numerical
    passivity check is then skipped. Not inherited: a subclass that overrides the law
    must declare it again (see :func:`warn_if_not_passive`)."""

    @abc.abstractmethod
    def statespace(self) -> ct.StateSpace:
        """The law as a StateSpace with inputs ``delta, delta_dot`` and output ``F``."""

    @abc.abstractmethod
    def dynamic_stiffness(self, omega: np.ndarray | float) -> np.ndarray:
        """Closed-form ``Z(j omega)`` (N/m) at angular frequencies ``omega`` (rad/s)."""

    def parameters(self) -> dict[str, Any]:
        """The model's parameters as a plain dict (for JSON and reprs)."""
        return asdict(self)

    def to_dict(self) -> dict[str, Any]:
        """``{"model": kind, "params": parameters()}``, the JSON form of a damper file."""
        return {"model": self.kind, "params": self.parameters()}

    def _repr_markdown_(self) -> str:
        rows = "\n".join(f"| `{k}` | {v:.6g} |" for k, v in self.parameters().items()
                         if isinstance(v, (int, float)))
        return f"**{type(self).__name__}**\n\n| parameter | value |\n|---|---|\n{rows}\n"


# Inside law_matrices only (a context-local, scoped flag): _named hands back the plain
# matrices instead of building a control.StateSpace, which costs ~0.1 ms per law.
_MATRICES_ONLY: ContextVar[bool] = ContextVar("ayd_ss_law_matrices_only", default=False)


class _RawLaw(NamedTuple):
    A: Any
    B: Any
    C: Any
    D: Any
    states: tuple[str, ...]


def _named(A, B, C, D, states: list[str]) -> ct.StateSpace:
    if _MATRICES_ONLY.get():
        return _RawLaw(A, B, C, D, tuple(states))  # type: ignore[return-value]
    # dt=0 explicitly: python-control leaves a stateless system at dt=None (either time base).
    return ct.ss(A, B, C, D, inputs=list(LAW_INPUTS), outputs=list(LAW_OUTPUTS), states=states,
                 dt=0)


def law_statespace(law: DamperModel | ct.StateSpace, *, what: str = "damper") -> ct.StateSpace:
    """Validate a constitutive law and return it as a StateSpace.

    Parameters
    ----------
    law : DamperModel or control.StateSpace
        A damper model, or a raw StateSpace following the convention above.
    what : str
        Name used in error messages.

    Returns
    -------
    control.StateSpace
        With inputs ``delta, delta_dot`` and output ``F``.

    Raises
    ------
    ValueError
        If the signals are not ``delta, delta_dot -> F``, the system is discrete-time or
        complex, or it is not asymptotically stable.
    """
    if isinstance(law, DamperModel):
        sys = law.statespace()
    elif isinstance(law, ct.StateSpace):
        sys = law
    else:
        raise ValueError(
            f"{what}={law!r} is not allowed: expected a DamperModel or a control.StateSpace "
            "with inputs ('delta', 'delta_dot') and output 'F'"
        )
    if tuple(sys.input_labels) != LAW_INPUTS or tuple(sys.output_labels) != LAW_OUTPUTS:
        raise ValueError(
            f"{what} has signals {tuple(sys.input_labels)} -> {tuple(sys.output_labels)}: "
            f"expected inputs {LAW_INPUTS} and outputs {LAW_OUTPUTS}"
        )
    if not ct.isctime(sys, strict=False) or (sys.dt not in (0, None)):
        raise ValueError(f"{what} has dt={sys.dt!r}: expected a continuous-time system (dt=0)")
    mats = [np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D)]
    if any(np.iscomplexobj(m) and np.any(m.imag != 0) for m in mats):
        raise ValueError(f"{what} has complex matrices: expected a real system")
    if any(not np.all(np.isfinite(m)) for m in mats):
        raise ValueError(f"{what} has non-finite matrix entries: expected finite values")
    if sys.nstates:
        check_stable(np.asarray(sys.A, dtype=float), what)
    return sys


class LawMatrices(NamedTuple):
    """Validated numpy matrices of a constitutive law (read-only), see :func:`law_matrices`."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_labels: tuple[str, ...]

    @property
    def nstates(self) -> int:
        return self.A.shape[0]


def _matrices_of(sys: ct.StateSpace) -> LawMatrices:
    # law_statespace refused non-zero imaginary parts; .real drops a zero one silently
    mats = [np.array(np.asarray(m).real, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D)]
    for m in mats:
        m.flags.writeable = False
    return LawMatrices(*mats, tuple(sys.state_labels))


def _raw_matrices(law: DamperModel) -> LawMatrices | None:
    """The law's matrices without a StateSpace, or None (then take the full route)."""
    token = _MATRICES_ONLY.set(True)
    try:
        raw = law.statespace()
    except Exception:  # noqa: BLE001 - e.g. a law built from other laws' StateSpaces
        return None
    finally:
        _MATRICES_ONLY.reset(token)
    if not isinstance(raw, _RawLaw):
        return None
    try:
        mats = [np.array(m, ndmin=2) for m in raw[:4]]  # copies: safe to make read-only
    except Exception:  # noqa: BLE001
        return None
    n = len(raw.states)
    if n == 0:
        mats[:3] = [np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0))]
    A, B, C, D = mats
    # what ct.ss and law_statespace would refuse: let them raise their own errors
    if (A.shape != (n, n) or B.shape != (n, 2) or C.shape != (1, n) or D.shape != (1, 2)
            or any(m.dtype.kind not in "biuf" for m in mats)):
        return None
    out = [m.astype(float, copy=False) for m in mats]
    # a handful of entries: checked as Python floats, cheaper than one reduction per matrix
    if not all(map(math.isfinite, [x for m in out for x in m.ravel().tolist()])):
        return None
    if n == 1:
        if not out[0][0, 0] < 0:
            return None
    elif n:
        a = out[0]
        tri = not np.any(np.tril(a, -1)) or not np.any(np.triu(a, 1))
        try:  # raises: the full route then names the element
            check_stable(a, "damper", eigenvalues=np.diag(a) if tri else None)
        except ValueError:
            return None
    for m in out:
        m.setflags(write=False)
    return LawMatrices(*out, raw.states)


@lru_cache(maxsize=512)
def _cached_matrices(law: DamperModel) -> LawMatrices:
    fast = _raw_matrices(law)
    return fast if fast is not None else _matrices_of(law_statespace(law))


def law_matrices(law: DamperModel | ct.StateSpace, *, what: str = "damper") -> LawMatrices:
    """Validate a constitutive law and return its matrices (the fast path of assembly).

    Same checks and errors as :func:`law_statespace`. For a (hashable, frozen)
    :class:`DamperModel` the result is cached per parameter set, so a sweep builds each
    law's StateSpace once; a raw StateSpace (mutable) is validated every time.

    Parameters
    ----------
    law : DamperModel or control.StateSpace
    what : str
        Name used in error messages.

    Returns
    -------
    LawMatrices
        ``A, B, C, D`` (read-only float arrays) and the state labels.

    Examples
    --------
    >>> from ayd_ss.dampers import Maxwell
    >>> from ayd_ss.dampers._base import law_matrices
    >>> m = law_matrices(Maxwell(k=1e7, c=5e5))
    >>> m.nstates, m.state_labels, float(m.D[0, 0])
    (1, ('e',), 10000000.0)
    """
    if isinstance(law, DamperModel):
        try:
            return _cached_matrices(law)
        except Exception:  # noqa: BLE001 - unhashable, or invalid: redo it uncached below
            pass  # so that the error names ``what`` exactly as law_statespace does
    return _matrices_of(law_statespace(law, what=what))


def law_dynamic_stiffness(
    law: DamperModel | ct.StateSpace, omega: np.ndarray | float
) -> np.ndarray:
    """``Z(j omega)`` of any law, evaluated from its StateSpace.

    ``Z(s) = H_delta(s) + s H_rate(s)`` with ``H`` the two input channels.
    """
    sys = law_statespace(law)
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    s = 1j * w
    A = np.asarray(sys.A, dtype=float)
    B = np.asarray(sys.B, dtype=float)
    C = np.asarray(sys.C, dtype=float)
    D = np.asarray(sys.D, dtype=float)
    b_eff = B[:, :1] + s[None, :] * B[:, 1:2]  # (n, len(w))
    d_eff = D[0, 0] + s * D[0, 1]
    if A.shape[0] == 0:
        return d_eff
    n = A.shape[0]
    # Solve (sI - A) x = b for all frequencies at once.
    lhs = s[:, None, None] * np.eye(n)[None] - A[None]
    x = np.linalg.solve(lhs, b_eff.T[:, :, None])[:, :, 0]
    return (x @ C[0]) + d_eff


def warn_if_not_passive(law: DamperModel | ct.StateSpace, what: str = "damper") -> None:
    """Warn with :class:`PassivityWarning` if the law is not passive.

    Library models whose class declares :attr:`DamperModel.passive_by_construction` and
    whose numeric parameters are all non-negative are passive without a check; any other
    law gets the exact check of :func:`ayd_ss.dampers.is_passive` (cached per parameter
    set for hashable models).
    """
    if _passive_by_construction(law):
        return
    if not _is_passive(law):
        warnings.warn(
            f"{what} is not passive (negative loss stiffness Im Z(j omega) at some frequency, "
            "or negative static stiffness): it can inject energy into the vehicle",
            PassivityWarning,
            stacklevel=3,
        )


def _passive_by_construction(law) -> bool:
    if not isinstance(law, DamperModel) or not type(law).__dict__.get(
            "passive_by_construction", False):
        return False
    values = []
    for name in _field_names(type(law)):
        v = getattr(law, name)
        values.extend(v if isinstance(v, (list, tuple)) else [v])
    return all(isinstance(v, (int, float)) and math.isfinite(v) and v >= 0 for v in values)


@lru_cache(maxsize=64)
def _field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in fields(cls))  # fields() is slow; a class's are fixed


@lru_cache(maxsize=512)
def _cached_is_passive(law: DamperModel) -> bool:
    from .passivity import is_passive  # local: passivity imports this module

    return is_passive(law)


def _is_passive(law) -> bool:
    if isinstance(law, DamperModel):
        try:
            return _cached_is_passive(law)
        except TypeError:
            pass
    from .passivity import is_passive

    return is_passive(law)
