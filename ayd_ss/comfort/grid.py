"""The design grid: many Maxwell damper configurations of one vehicle at many speeds.

:func:`grid_variances` shares one eigendecomposition per configuration among all its
speeds and several weightings (the one kernel, :func:`ayd_ss.comfort.kernel.
delayed_variances`, on the stack ``(b, s)``); the points the closed form refuses are
recomputed by the robust route of that one configuration and flagged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._deprecation import renamed_keywords
from .._threads import one_blas_thread
from .._validation import one_of, positive_int
from ..dampers import Maxwell
from ..options import get_options
from ..weighting.filters import WEIGHTINGS
from .closed_form import (
    accuracy_verdict,
    closed_form_applies,
    counted_accuracy_warnings,
    run_blocks,
    track_coefficients,
    warn_accuracy,
)
from .kernel import delayed_variances, speed_parts, stack_modal
from .model import ComfortModel, _wab_modal
from .operating_point import OperatingPoint, user_point
from .prepared import BATCH_INSTEAD, refuse_nonlinear
from .template import as_layout, reduced_batch

__all__ = ["GridVariances", "grid_variances"]

@dataclass(frozen=True)
class GridVariances:
    """What :func:`grid_variances` computed.

    Attributes
    ----------
    weighted : ndarray (nweight, nv, ns, npoints)
        Weighted acceleration variances (m^2/s^4), one block per name of ``weightings``.
    unweighted : ndarray (nv, ns, npoints)
        Unweighted acceleration variances (m^2/s^4), as the second value of
        :meth:`ComfortModel.variances <ayd_ss.comfort.model.ComfortModel.variances>`.
    fallback : ndarray of bool (nv, ns)
        Points computed by the robust path (:class:`~ayd_ss.comfort.model.ComfortModel`).
    status : ndarray of str (nv, ns)
        ``"ok"``, or ``"error: <one line>"`` where even the robust path failed (e.g. an
        unstable vehicle); the values there are NaN.
    points : tuple of str
        Point names of the trailing axis.
    weightings : tuple of str
        Names of the leading axis of ``weighted``.
    """

    weighted: np.ndarray
    unweighted: np.ndarray
    fallback: np.ndarray
    status: np.ndarray
    points: tuple[str, ...]
    weightings: tuple[str, ...] = ()

    @property
    def n_fallback(self) -> int:
        """Number of (vehicle, speed) points computed by the robust path."""
        return int(np.count_nonzero(self.fallback))

    @property
    def n_error(self) -> int:
        """Number of (vehicle, speed) points without a value (status ``error: ...``)."""
        return int(np.count_nonzero(self.status != "ok"))


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return f"error: {text}"


@renamed_keywords(workers="jobs")
@one_blas_thread  # many small matrices: BLAS threads would only contend
def grid_variances(vehicle, speed_ms, k, c, alpha, *, track=None,
                   weightings=("en12299",), jobs=1) -> GridVariances:
    """Variances of many Maxwell damper configurations of one vehicle at many speeds.

    The design-grid kernel of :mod:`ayd_ss.studies.sweep`: configuration ``i`` (``k[i]``,
    ``c[i]``, ``alpha[i]`` in every anti-yaw position of ``vehicle``) is evaluated at every
    speed. Each configuration's matrix is assembled by broadcasting
    (:class:`~ayd_ss.comfort.template.PlantFamily`) and eigendecomposed once, in a stack;
    the speed enters only the residue sums of the closed form (track filter poles,
    delays), so a configuration costs one eigendecomposition however many speeds it has.
    No Vehicle or ComfortModel is
    built per configuration, except where the closed form refuses (the same tests as
    :func:`nmv_many`: ill-conditioned eigenvectors, close poles, an unstable vehicle, a
    law the assembly residualises, a spectrum without the ORE second-order form such as
    FRA or a tabulated fit): those points are recomputed by
    :meth:`ComfortModel.variances_batch <ayd_ss.comfort.model.ComfortModel.variances_batch>`
    of that one configuration and flagged in ``fallback``.

    Parameters
    ----------
    vehicle : Vehicle, VehicleParameters, callable or None
        The base vehicle (None: the reference vehicle); its own damper is replaced by each
        configuration's Maxwell law. See :func:`as_layout`.
    speed_ms : array_like (ns,) or OperatingPoint
        Speeds, m/s, in (0, 600 km/h]; or an :class:`~ayd_ss.comfort.operating_point.
        OperatingPoint` (its speeds and track; ``track`` is then not given).
    k, c : array_like (nv,)
        Maxwell stiffness (N/m) and damping (N s/m) of each configuration, > 0.
    alpha : array_like (nv,)
        Mounting angle of each configuration, **radians**, in ``[0, pi/2]``.
    track : str, float or spectrum, optional
        As :func:`ayd_ss.nmv` (``"low"`` when None).
    weightings : sequence of str
        Names of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (e.g. ``"en12299"`` for
        NMV_z, ``"sperling"`` for W_z: ``RIDE_INDICES[name].weighting``).
    jobs : int
        Threads over blocks of vehicles (numpy releases the GIL in its kernels).
        ``workers`` is its deprecated former name.

    Returns
    -------
    GridVariances
        ``weighted`` (nweight, nv, ns, npoints), ``unweighted`` (nv, ns, npoints),
        ``fallback`` and ``status`` (nv, ns), ``points``.

    Raises
    ------
    ValueError
        For arrays of the wrong shape, an unknown weighting, a vehicle of another type or
        one with a nonlinear damper.

    Examples
    --------
    >>> import numpy as np
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.comfort.model import ComfortModel
    >>> g = grid_variances(None, [30.0, 60.0, 90.0], [1e7, 2e7], [5e5, 5e5],
    ...                    np.radians([10.0, 10.0]), weightings=("en12299", "sperling"))
    >>> g.weighted.shape, g.unweighted.shape, g.points
    ((2, 2, 3, 3), (2, 3, 3), ('C', 'B1', 'B2'))
    >>> ref, _ = ComfortModel(Vehicle.from_paper(2e7, 5e5, 10.0)).variances(60.0)
    >>> bool(np.max(np.abs(g.weighted[0, 1, 1] / ref - 1)) < 1e-9)
    True
    """
    from ..dampers.reduction import FAST_RATE

    policy = get_options()
    refuse_nonlinear(vehicle, "grid_variances", BATCH_INSTEAD)
    layout = as_layout(vehicle)
    t = reduced_batch(layout)
    # the one conversion of the speeds (0, 600] km/h and the track (its weighting unused:
    # the grid takes its own list)
    point = user_point(speed_ms, track, None, "grid_variances", kmh=False, one=False,
                       name="speed_ms")
    sp, spec = point.speeds, point.spectrum
    arrays = [np.asarray(x, dtype=float) for x in (k, c, alpha)]
    for name, x in zip(("k", "c", "alpha"), arrays):
        if x.ndim != 1 or x.shape != arrays[0].shape:
            raise ValueError(f"{name} of shape {x.shape} is not allowed: expected 1-D arrays "
                             f"k, c, alpha of one length (k has shape {arrays[0].shape})")
    k, c, alpha = arrays
    if isinstance(weightings, str) or not len(weightings):
        raise ValueError(f"weightings={weightings!r} is not allowed: expected a non-empty "
                         "sequence of weighting names, e.g. ('en12299',)")
    weightings = tuple(one_of("weightings", w, WEIGHTINGS) for w in weightings)
    jobs = positive_int("jobs", jobs)
    nv, ns, npt, nwt = len(k), len(sp), len(t.points), len(weightings)
    weighted = np.full((nwt, nv, ns, npt), np.nan)
    unweighted = np.full((nv, ns, npt), np.nan)
    ok = np.zeros((nv, ns), bool)
    est = np.zeros(nv)
    wabs = [_wab_modal(w)[1] for w in weightings]
    if nv and t.closed_form and closed_form_applies(spec) \
            and all(w is not None for w in wabs):
        coef = [np.asarray(x, dtype=float).reshape(1, -1)
                for x in track_coefficients(spec, sp)]
        parts = speed_parts(sp[None, :], *coef, t.distances, wabs, policy)
        size = max(1, policy.grid_points // ns)

        def run(lo):
            sl = slice(lo, min(lo + size, nv))
            stack = stack_modal(t.at(k[sl], c[sl], alpha[sl]), wabs, policy)
            weighted[:, sl], unweighted[sl], ok[sl] = delayed_variances(stack, parts)
            est[sl] = stack.error

        run_blocks(run, range(0, nv, size), jobs)
    # the assembly residualises k/c >= FAST_RATE (fewer states): not the template's matrix
    ok[k / c >= FAST_RATE] = False
    fallback = ~ok
    status = np.full((nv, ns), "ok", dtype=object)
    n_warned = int(np.count_nonzero(ok.any(axis=1) & (accuracy_verdict(est, policy) == 1)))
    for i in np.flatnonzero(fallback.any(axis=1)):  # the robust path, one vehicle each
        idx = np.flatnonzero(fallback[i])
        with counted_accuracy_warnings() as held:  # (no threads run here)
            try:
                model_in = layout.model(Maxwell(float(k[i]), float(c[i])), float(alpha[i]))
                for w, name in enumerate(weightings):
                    vw, vu = ComfortModel(model_in, weighting=name).variances_at(
                        OperatingPoint(sp[idx], spec, name))
                    weighted[w, i, idx] = vw
                    if w == 0:
                        unweighted[i, idx] = vu
            except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
                weighted[:, i, idx] = np.nan
                unweighted[i, idx] = np.nan
                status[i, idx] = _one_line(exc)
        n_warned += bool(held)  # one summary counts each configuration once
    warn_accuracy(n_warned, nv, policy, stacklevel=3)
    return GridVariances(weighted, unweighted, fallback, status.astype(str), t.points,
                         weightings)
