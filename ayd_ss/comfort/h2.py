"""H2 norms and variances by Lyapunov equations, with and without exact delays.

The numerical kernels, all on plain numpy matrices:

* :func:`lyapunov_variance`: ``diag(C P C^T)`` with ``A P + P A^T + B B^T = 0`` (the H2
  norm of a delay-free, strictly proper system driven by unit white noise).
* :func:`delayed_variance_gramian` (defined in :mod:`ayd_ss.comfort.robust`): the
  exact-delay formula of docs/model.md#model-variance,
  ``sum_j B_j^T Q B_j + 2 sum_{j<k} B_j^T exp(A^T (tau_k - tau_j)) Q B_k`` with the
  observability Gramian ``Q``. The robust reference path (``scipy.linalg.expm``).

The closed form of the same exact-delay variance, for stacks of plants at many speeds, is
the kernel of :mod:`ayd_ss.comfort.kernel`.

python-control's ``norm(sys, 2)`` is not used: without slycot it returns ``inf`` for
stable systems whose Gramian has slightly negative eigenvalues (see the project's notes).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .._validation import check_stable
from .robust import delayed_variance_gramian
from .robust import lyapunov_residual as _check_residual

__all__ = ["lyapunov_variance", "delayed_variance_gramian"]


def lyapunov_variance(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray | None = None,
                      *, what: str = "system") -> np.ndarray:
    """Output variances of ``x' = Ax + Bw, y = Cx`` driven by unit-intensity white noise.

    Parameters
    ----------
    A, B, C : ndarray
        A strictly proper, asymptotically stable system.
    D : ndarray, optional
        Must be zero (a feedthrough of white noise has infinite variance).
    what : str
        Name used in error messages.

    Returns
    -------
    ndarray
        ``diag(C P C^T)``, one variance per output (the squared H2 norm of each row).

    Raises
    ------
    UnstableSystemError
        If ``A`` has an eigenvalue with ``Re >= 0``.
    ValueError
        If ``D`` is not zero.
    """
    if D is not None and np.any(np.asarray(D) != 0):
        raise ValueError(f"{what} has a non-zero feedthrough D: its H2 norm is infinite")
    check_stable(A, what)
    P = sla.solve_continuous_lyapunov(A, -B @ B.T)
    P = 0.5 * (P + P.T)
    var = np.einsum("ij,jk,ik->i", C, P, C)
    _check_residual(A, P, B @ B.T, what)
    return var
