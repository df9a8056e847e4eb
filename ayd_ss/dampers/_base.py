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
import warnings
from dataclasses import asdict, dataclass
from typing import Any, ClassVar

import control as ct
import numpy as np

from .._validation import check_stable

__all__ = [
    "LAW_INPUTS",
    "LAW_OUTPUTS",
    "DamperModel",
    "law_statespace",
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


def _named(A, B, C, D, states: list[str]) -> ct.StateSpace:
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
    """Warn with :class:`PassivityWarning` if the law is not passive."""
    from .passivity import is_passive  # local: passivity imports this module

    if not is_passive(law):
        warnings.warn(
            f"{what} is not passive (negative loss stiffness Im Z(j omega) at some frequency, "
            "or negative static stiffness): it can inject energy into the vehicle",
            PassivityWarning,
            stacklevel=3,
        )
