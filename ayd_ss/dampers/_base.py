"""The constitutive-law protocol shared by every connection element.

A constitutive law is a causal LTI map from an element's elongation to its axial
force (tension positive), ``F(s) = Z(s) delta(s)``. It is realised as

    x' = A x + B [delta, delta_dot]^T,    F = C x + D [delta, delta_dot]^T

with

* inputs ``("delta", "delta_dot")``: elongation (m) and elongation rate (m/s),
* output ``("F",)``: axial force (N),
* any number of internal states (their names are kept, prefixed by the element name),
* every eigenvalue of ``A`` strictly in the left half-plane.

The rate input lets improper laws such as Kelvin-Voigt (``Z = k + c s``) be written
as a proper system: ``F = [k, c] [delta, delta_dot]^T``. Its dynamic stiffness is
``Z(s) = C (sI - A)^-1 (B_delta + s B_rate) + D_delta + s D_rate``.

The primitive of a law is :meth:`DamperModel.matrices`, which returns these four
matrices and the state names as :class:`LawMatrices`; :meth:`DamperModel.statespace`
wraps them in a named :class:`control.StateSpace`. Anything that follows the convention
can be the anti-yaw damper: a :class:`DamperModel` subclass (implementing ``matrices()``,
or ``statespace()`` for laws built from other StateSpaces) or a raw
``control.StateSpace``. A raw StateSpace's signals are matched by name: its inputs may
come in either order (``["delta_dot", "delta"]`` is reordered), its output must be ``F``.

Library laws are written in a *rate-driven* realisation: states that relax quickly are
driven by ``delta_dot`` only and the force is not the difference of two large terms
(e.g. Maxwell's state is the spring's elongation, ``F = k r``, not the dashpot's,
``F = k (delta - e)``). That keeps them accurate in the vehicle at any stiffness and
lets :mod:`ayd_ss.dampers.reduction` remove states far faster than the vehicle.
"""

from __future__ import annotations

import abc
import math
from dataclasses import asdict, dataclass
from functools import lru_cache
from typing import Any, ClassVar, NamedTuple

import numpy as np

from .._lazy import control as ct
from .._lazy import is_statespace
from .._validation import check_stable

__all__ = [
    "LAW_INPUTS",
    "LAW_OUTPUTS",
    "DamperModel",
    "law_statespace",
    "LawMatrices",
    "law_matrices",
    "law_dynamic_stiffness",
]

LAW_INPUTS = ("delta", "delta_dot")
"""Input names of every law: elongation (m) and elongation rate (m/s), in this order."""
LAW_OUTPUTS = ("F",)
"""Output name of every law: the axial force (N), tension positive."""


class LawMatrices(NamedTuple):
    """Validated numpy matrices of a constitutive law (read-only), see :func:`law_matrices`.

    ``A`` (n, n), ``B`` (n, 2), ``C`` (1, n), ``D`` (1, 2): float arrays, inputs in the
    order ``delta, delta_dot``.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_labels: tuple[str, ...]

    @property
    def nstates(self) -> int:
        return self.A.shape[0]

    @classmethod
    def of(cls, A, B, C, D, states=()) -> LawMatrices:
        """Read-only float copies of ``A, B, C, D`` (a law without states may pass ``[]``).

        Raises
        ------
        ValueError
            If the shapes do not fit one output, two inputs and ``len(states)`` states,
            or an entry is complex or not finite.
        """
        states = tuple(str(s) for s in states)
        n = len(states)
        mats = []
        for name, m, shape in (("A", A, (n, n)), ("B", B, (n, 2)), ("C", C, (1, n)),
                               ("D", D, (1, 2))):
            a = np.asarray(m)
            if a.size == 0 and 0 in shape:
                a = np.zeros(shape)
            if a.dtype.kind == "c":
                if np.any(a.imag != 0):
                    raise ValueError("{what} has complex matrices: expected a real system")
                a = a.real
            if a.shape != shape or a.dtype.kind not in "biuf":
                raise ValueError(f"{{what}} has {name} of shape {a.shape}: expected {shape} "
                                 f"for {n} state(s), inputs {LAW_INPUTS}, output 'F'")
            a = np.array(a, dtype=float)  # a copy: safe to make read-only
            a.flags.writeable = False
            mats.append(a)
        # one finiteness test for all four (a sum of finite entries can only overflow to
        # inf when entries are near 1e308; then the per-matrix test decides)
        if not math.isfinite(sum(float(a.sum()) for a in mats)) \
                and not all(np.isfinite(a).all() for a in mats):
            raise ValueError("{what} has non-finite matrix entries: expected finite values")
        return cls(*mats, states)


def _statespace_of(m: LawMatrices) -> ct.StateSpace:
    # dt=0 explicitly: python-control leaves a stateless system at dt=None (either time base).
    return ct.ss(m.A, m.B, m.C, m.D, inputs=list(LAW_INPUTS), outputs=list(LAW_OUTPUTS),
                 states=list(m.state_labels), dt=0)


def _named(A, B, C, D, states: list[str]) -> ct.StateSpace:
    """A law StateSpace with the convention's signal names (for ``statespace()`` overrides)."""
    return ct.ss(A, B, C, D, inputs=list(LAW_INPUTS), outputs=list(LAW_OUTPUTS), states=states,
                 dt=0)


@dataclass(frozen=True)
class DamperModel(abc.ABC):
    """Base class of constitutive laws.

    A subclass is a frozen dataclass of its parameters (SI units) that implements
    :meth:`matrices` (its realisation) and, in closed form, :meth:`dynamic_stiffness`.
    Everything else (:meth:`statespace`, validation, use in the vehicle, passivity
    checks, serialisation) is built on that surface. A subclass may implement
    :meth:`statespace` instead of :meth:`matrices` (a law composed of other
    StateSpaces); whichever of the two is defined lower in the class hierarchy wins.
    """

    kind: ClassVar[str] = ""
    """Short registry name, e.g. ``"maxwell"`` (used by the CLI and JSON files)."""

    passive_by_construction: ClassVar[bool] = False
    """``True`` on a class whose laws are networks of springs, dampers and inerters with
    non-negative parameters, hence passive for every valid parameter set: the numerical
    passivity check is then skipped. Not inherited: a subclass that overrides the law
    must declare it again (see :func:`ayd_ss.dampers.warn_if_not_passive`)."""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        # The lower of the two definitions wins: a subclass that overrides statespace()
        # of a library law gets matrices() from it, and vice versa.
        super().__init_subclass__(**kwargs)
        own = cls.__dict__
        if "statespace" in own and "matrices" not in own:
            cls.matrices = DamperModel._matrices_from_statespace  # type: ignore[method-assign]
        elif "matrices" in own and "statespace" not in own:
            cls.statespace = DamperModel.statespace  # type: ignore[method-assign]

    def matrices(self) -> LawMatrices:
        """The law's realisation ``A, B, C, D`` and state names (see the module docs)."""
        raise NotImplementedError(
            f"{type(self).__name__} implements neither matrices() nor statespace(): "
            "expected one of them")

    def _matrices_from_statespace(self) -> LawMatrices:
        return _checked_matrices(self.statespace(), "damper")

    def statespace(self) -> ct.StateSpace:
        """The law as a StateSpace with inputs ``delta, delta_dot`` and output ``F``."""
        return _statespace_of(law_matrices(self))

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


def _reordered(sys: ct.StateSpace, what: str) -> tuple[np.ndarray, ...]:
    """``B, D`` with their columns in the order ``delta, delta_dot`` (matched by name)."""
    ins, outs = tuple(sys.input_labels), tuple(sys.output_labels)
    if sorted(ins) != sorted(LAW_INPUTS) or outs != LAW_OUTPUTS:
        raise ValueError(
            f"{what} has signals {ins} -> {outs}: expected inputs {LAW_INPUTS} (in any "
            f"order) and outputs {LAW_OUTPUTS}"
        )
    cols = [ins.index(name) for name in LAW_INPUTS]
    return np.asarray(sys.B)[:, cols], np.asarray(sys.D)[:, cols]


def _checked_matrices(law: ct.StateSpace | LawMatrices, what: str) -> LawMatrices:
    """Signals, time base, shapes, finiteness and stability of one realisation."""
    if is_statespace(law):
        if not ct.isctime(law, strict=False) or (law.dt not in (0, None)):
            raise ValueError(
                f"{what} has dt={law.dt!r}: expected a continuous-time system (dt=0)")
        B, D = _reordered(law, what)
        raw = (law.A, B, law.C, D, law.state_labels)
    elif isinstance(law, LawMatrices):
        if _already_checked(law):
            return _stable(law, what)
        raw = law
    else:
        raise ValueError(
            f"{what}={law!r} is not allowed: expected a DamperModel, LawMatrices or a "
            "control.StateSpace with inputs ('delta', 'delta_dot') and output 'F'"
        )
    try:
        m = LawMatrices.of(*raw)
    except ValueError as exc:
        raise ValueError(str(exc).replace("{what}", what)) from None
    return _stable(m, what)


def _already_checked(m: LawMatrices) -> bool:
    """Built by :meth:`LawMatrices.of` (read-only float arrays of the law's shapes): its
    shapes and finiteness were checked there, so a second copy would only cost time."""
    n = len(m.state_labels)
    A, B, C, D = m[:4]
    try:  # unrolled: this runs for every new law of a sweep
        return (A.dtype is _F8 and B.dtype is _F8 and C.dtype is _F8 and D.dtype is _F8
                and type(A) is type(B) is type(C) is type(D) is np.ndarray
                and not (A.flags.writeable or B.flags.writeable or C.flags.writeable
                         or D.flags.writeable)
                and A.shape == (n, n) and B.shape == (n, 2) and C.shape == (1, n)
                and D.shape == (1, 2))
    except AttributeError:  # not arrays
        return False


_F8 = np.dtype(np.float64)  # the native float64 dtype (another byte order is checked anew)


def _stable(m: LawMatrices, what: str) -> LawMatrices:
    if m.nstates == 1:  # the common case, without an eigenvalue solver
        if not m.A[0, 0] < 0:
            check_stable(m.A, what)  # raises with the usual message
    elif m.nstates:
        check_stable(m.A, what)
    return m


def value_keyed(law) -> bool:
    """Whether ``law`` may key a cache: its own class defines its equality (as a dataclass
    of its parameters does). A subclass that inherits the equality of another class
    compares by that class's fields only, so laws of other parameters would share an
    entry; it is validated every time instead."""
    return "__eq__" in type(law).__dict__


@lru_cache(maxsize=512)
def _cached_matrices(law: DamperModel) -> LawMatrices:
    return _checked_matrices(law.matrices(), "damper")


def law_matrices(law: DamperModel | ct.StateSpace, *, what: str = "damper") -> LawMatrices:
    """Validate a constitutive law and return its matrices (the fast path of assembly).

    For a (hashable, frozen) :class:`DamperModel` the result is cached per parameter set,
    so a sweep validates each law once; a raw StateSpace (mutable) is validated every
    time. Its inputs are matched by name and reordered to ``delta, delta_dot``.

    Parameters
    ----------
    law : DamperModel or control.StateSpace
    what : str
        Name used in error messages.

    Returns
    -------
    LawMatrices
        ``A, B, C, D`` (read-only float arrays) and the state labels.

    Raises
    ------
    ValueError
        If the signals are not ``delta, delta_dot -> F``, the system is discrete-time or
        complex, has non-finite entries, or is not asymptotically stable
        (:class:`~ayd_ss.UnstableSystemError`).

    Examples
    --------
    >>> from ayd_ss.dampers import Maxwell
    >>> from ayd_ss.dampers._base import law_matrices
    >>> m = law_matrices(Maxwell(k=1e7, c=5e5))
    >>> m.nstates, m.state_labels, float(m.C[0, 0])
    (1, ('r',), 10000000.0)
    """
    if isinstance(law, DamperModel):
        try:
            if value_keyed(law):
                return _cached_matrices(law)
        except TypeError:  # not hashable (a user subclass that is not frozen): uncached
            pass
        except ValueError:
            pass  # redo it uncached so that the error names ``what``
        try:
            raw = law.matrices()
        except ValueError as exc:  # LawMatrices.of in matrices(): its message names no law
            if "{what}" not in str(exc):
                raise
            raise ValueError(str(exc).replace("{what}", what)) from None
        return _checked_matrices(raw, what)
    if is_statespace(law):
        return _checked_matrices(law, what)
    raise ValueError(
        f"{what}={law!r} is not allowed: expected a DamperModel or a control.StateSpace "
        "with inputs ('delta', 'delta_dot') and output 'F'"
    )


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
        With inputs ``delta, delta_dot`` (in that order) and output ``F``: ``law`` itself
        when it is a StateSpace in that order already.

    Raises
    ------
    ValueError
        As :func:`law_matrices`.
    """
    m = law_matrices(law, what=what)
    if is_statespace(law) and tuple(law.input_labels) == LAW_INPUTS:
        return law
    return _statespace_of(m)


def law_dynamic_stiffness(
    law: DamperModel | ct.StateSpace, omega: np.ndarray | float
) -> np.ndarray:
    """``Z(j omega)`` of any law, evaluated from its realisation.

    ``Z(s) = H_delta(s) + s H_rate(s)`` with ``H`` the two input channels.
    """
    return _dynamic_stiffness(law_matrices(law), omega)


def _dynamic_stiffness(m: LawMatrices, omega: np.ndarray | float) -> np.ndarray:
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    s = 1j * w
    A, B, C, D = m.A, m.B, m.C, m.D
    d_eff = D[0, 0] + s * D[0, 1]
    n = A.shape[0]
    if n == 0:
        return d_eff
    b_eff = B[:, :1] + s[None, :] * B[:, 1:2]  # (n, len(w))
    # Solve (sI - A) x = b for all frequencies at once.
    lhs = s[:, None, None] * np.eye(n)[None] - A[None]
    x = np.linalg.solve(lhs, b_eff.T[:, :, None])[:, :, 0]
    return (x @ C[0]) + d_eff
