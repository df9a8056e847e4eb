"""Batched comfort indices: many different Maxwell damper configurations in one call.

:func:`nmv_many` evaluates NMV_z (or another registered ride index) of a vehicle for
arrays of speeds, damper stiffnesses ``k``, dampings ``c`` and mounting angles ``alpha``,
each configuration different; :func:`grid_variances` evaluates a design grid (each
configuration at every speed of a list, several weightings at once), sharing one
eigendecomposition per configuration among its speeds. Neither builds a ``Vehicle``, a
description or a python-control object per configuration:

1. **Assembly by broadcasting.** With Maxwell anti-yaw dampers the vehicle matrix is
   ``A = A0 + k S(alpha) + (k/c) T(alpha)``: ``A0`` is the vehicle without anti-yaw
   dampers (one extra, decoupled state per damper), the damper's kinematic row is
   ``G_e = sin(alpha) u_e + cos(alpha) w_e`` and, per damper ``e``, the law in its
   rate-driven form (:class:`~ayd_ss.dampers.Maxwell`: spring elongation ``r``,
   ``r' = delta_dot - (k/c) r``, ``F = k r``) adds ``-k G_e^T s_e / m`` to the
   acceleration rows and ``G_e / s_e`` (on the velocities), ``-k/c`` to its own state
   row, where ``s_e`` is the assembly's power-of-two state scaling of stiff laws
   (:func:`ayd_ss.model.assembly._balanced`, reproduced here per configuration).
   A configuration whose relaxation rate ``k/c`` reaches the assembly's residualisation
   threshold (:data:`ayd_ss.dampers.reduction.FAST_RATE`) has fewer states and goes to
   the robust path. ``A0``, ``u_e`` and ``w_e`` are read from the descriptions and the
   assembly of the vehicle's layout (:func:`as_layout`: the reference vehicle, any
   :class:`~ayd_ss.Vehicle` - parameters, rigid or 1-4 mode carbody, its points - or a
   callable ``describe(law, alpha) -> VehicleDescription`` for any other layout, e.g.
   three bogies), so the template cannot drift from the per-configuration assembly:
   :func:`maxwell_batch` compares the two before returning a template, and a test holds
   :meth:`PlantFamily.matrices` equal to ``Vehicle(...).matrices`` to 1e-12. **A
   Vehicle's own anti-yaw damper and angle are replaced** by each configuration's
   Maxwell ``(k, c, alpha)``.
2. **Stacked eigendecompositions** (``np.linalg.eig`` on an ``(N, n, n)`` stack), per
   independent block of ``A`` (the mirror symmetry of the paper's layout splits it in
   two, :func:`reduced_batch`).
3. **The closed-form residue variance**: the one kernel of every closed-form caller,
   :func:`ayd_ss.comfort.kernel.delayed_variances`, here on a stack of configurations
   with one speed each (for :func:`grid_variances`, every configuration at every speed:
   only the track filter's poles and the delays depend on the speed).

The template lives in :mod:`ayd_ss.comfort.template`, the kernel in
:mod:`ayd_ss.comfort.kernel`, its acceptance rules in :mod:`ayd_ss.comfort.closed_form`,
the grid in :mod:`ayd_ss.comfort.grid`; this module keeps :func:`nmv_many` and re-exports
the others' public names.

Configurations where the closed form is refused (an ill-conditioned eigenvector matrix,
a vehicle pole on a weighting pole, a track-filter pole on a path pole, an unstable
vehicle, a spectrum without the ORE second-order form such as FRA or a tabulated fit, or
a non-physical value) are recomputed one by one by the robust path
(:class:`~ayd_ss.comfort.model.ComfortModel`, closed form or Gramian + ``expm``, with its
error estimate: a result it cannot vouch for raises
:class:`~ayd_ss.NumericalAccuracyError`), and counted (:attr:`BatchResult.fallback`,
:attr:`GridVariances.fallback`).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .._deprecation import renamed_keywords
from .._threads import one_blas_thread
from .._validation import NumericalAccuracyError, positive_int
from ..dampers import Maxwell
from ..options import DEFAULT_POLICY, get_options
from ..weighting.filters import WEIGHTINGS
from .caches import owned
from .closed_form import (
    accuracy_verdict,
    closed_form_applies,
    counted_accuracy_warnings,
    run_blocks,
    track_coefficients,
    warn_accuracy,
)
from .grid import GridVariances, grid_variances
from .kernel import delayed_variances, speed_parts, stack_modal
from .model import ComfortModel, _wab_modal, as_spectrum, nmv_from_rms
from .operating_point import OperatingPoint
from .prepared import BATCH_INSTEAD, refuse_nonlinear
from .template import (
    DescribedLayout,
    PlantFamily,
    PlantStack,
    VehicleLayout,
    as_layout,
    maxwell_batch,
    plant_family,
    reduced_batch,
)

__all__ = ["PlantFamily", "PlantStack", "plant_family", "maxwell_batch", "reduced_batch",
           "BatchResult", "nmv_many",
           "nmv_many_result",
           "batch_variances", "index_names", "VehicleLayout", "DescribedLayout", "as_layout",
           "GridVariances", "grid_variances"]

_MOVED_TO_OPTIONS = {"COND_LIMIT": "cond_limit", "TRACK_POLE_SEP": "track_pole_sep",
                     "CHUNK": "chunk", "GRID_POINTS": "grid_points"}


def __getattr__(name: str):
    if name == "MaxwellBatch":  # the former name of the plant family
        warnings.warn("ayd_ss.comfort.batched.MaxwellBatch is deprecated: use PlantFamily",
                      DeprecationWarning, stacklevel=2)
        return PlantFamily
    # the former module constants: now fields of ayd_ss.options.Policy
    if name in _MOVED_TO_OPTIONS:
        field = _MOVED_TO_OPTIONS[name]
        warnings.warn(f"ayd_ss.comfort.batched.{name} is deprecated: use "
                      f"ayd_ss.options.get_options().{field} (and set_options({field}=...))",
                      DeprecationWarning, stacklevel=2)
        return getattr(DEFAULT_POLICY, field)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@dataclass(frozen=True)
class BatchResult:
    """What :func:`nmv_many_result` computed.

    Attributes
    ----------
    values : ndarray (..., npoints)
        The index at every configuration and point.
    rms : ndarray (..., npoints)
        Weighted RMS acceleration (m/s^2) with the index's weighting.
    fallback : ndarray of bool (...)
        Configurations computed by the robust per-configuration path.
    points : tuple of str
        Point names of the trailing axis (C, B1, B2: centre, front, rear).
    index, weighting : str
    """

    values: np.ndarray
    rms: np.ndarray
    fallback: np.ndarray
    points: tuple[str, ...]
    index: str
    weighting: str

    @property
    def n_fallback(self) -> int:
        """Number of configurations that used the robust path."""
        return int(np.count_nonzero(self.fallback))


def index_names() -> tuple[str, ...]:
    """The ride indices :func:`nmv_many` accepts (``ayd_ss.comfort.indices`` if present)."""
    reg = _index_registry()
    return ("nmv",) if reg is None else tuple(reg)


def _index_registry():
    try:
        from . import indices  # noqa: PLC0415 - optional module of another work package
    except ImportError:
        return None
    return getattr(indices, "RIDE_INDICES", None)


def _index(index: str):
    """(weighting, vectorised rms -> value) of a ride index name."""
    reg = _index_registry()
    if reg is None:
        if index != "nmv":
            raise ValueError(f"index={index!r} is not allowed: expected 'nmv' (no registry "
                             "of other indices, ayd_ss.comfort.indices, is installed)")
        return "en12299", nmv_from_rms
    if index not in reg:
        raise ValueError(f"index={index!r} is not allowed: expected one of "
                         f"{', '.join(map(repr, reg))}")
    ix = reg[index]
    return ix.weighting, np.vectorize(ix.from_rms, otypes=[float])


def _speeds_kmh(speed_kmh, track, weighting) -> tuple[OperatingPoint, tuple[int, ...]]:
    """The one conversion of the speeds (any shape, km/h), track and weighting: the
    operating point of the flattened speeds, and their shape."""
    shape = np.shape(speed_kmh)
    flat = speed_kmh if not shape else np.ravel(speed_kmh)
    return OperatingPoint.from_kmh(flat, track, weighting, name="speed_kmh"), shape


def _checked(name, x, lo, hi, lo_open, what):
    x = np.asarray(x, dtype=float)
    bad = ~np.isfinite(x) | (x > hi) | ((x <= lo) if lo_open else (x < lo))
    if bad.any():
        v = float(x[bad].ravel()[0]) if x.ndim else float(x)
        raise ValueError(f"{name}={v!r} is not allowed: expected {what}")
    return x


@renamed_keywords(workers="jobs")
@one_blas_thread  # many small matrices: BLAS threads would only contend
def batch_variances(speed_ms, k, c, alpha, *, vehicle=None, track="low",
                    weighting="en12299", jobs=1, params=None):
    """Weighted variances of flat arrays of configurations (no input checks).

    Parameters
    ----------
    speed_ms, k, c, alpha : ndarray (N,)
        m/s, N/m, N s/m, rad: already checked.
    vehicle : None, VehicleParameters, Vehicle or callable
        See :func:`as_layout`; each configuration's Maxwell damper replaces the
        vehicle's own.
    track : str, float or spectrum with ``shaping_coefficients``
    weighting : str
    jobs : int
        Threads over blocks of ``get_options().chunk`` configurations (numpy releases the
        GIL in its kernels). ``workers`` is its deprecated former name.
    params : VehicleParameters, optional
        The earlier name of ``vehicle`` (for a VehicleParameters).

    Returns
    -------
    var : ndarray (N, npoints)
        Weighted variances, m^2/s^4.
    fallback : ndarray of bool (N,)

    Raises
    ------
    NumericalAccuracyError
        Naming the first configuration whose result even the robust route cannot vouch
        for (its error estimate above ``get_options().accuracy_limit``).
    """
    policy = get_options()
    refuse_nonlinear(vehicle, "batch_variances", BATCH_INSTEAD)
    t = reduced_batch(as_layout(vehicle if params is None else params))
    spec = as_spectrum(track)
    _, wab = _wab_modal(weighting)
    N = len(speed_ms)
    npt = len(t.points)
    var = np.empty((N, npt))
    ok = np.zeros(N, bool)
    est = np.zeros(N)
    if wab is not None and t.closed_form and closed_form_applies(spec):
        coef = [np.asarray(x, dtype=float) for x in track_coefficients(spec, speed_ms)]
        chunk = policy.chunk

        def run(lo):
            sl = slice(lo, min(lo + chunk, N))
            stack = stack_modal(t.at(k[sl], c[sl], alpha[sl]), (wab,), policy,
                                unweighted=False)
            parts = speed_parts(speed_ms[sl, None], *(x[sl, None] for x in coef),
                                t.distances, (wab,), policy)
            w, _, accepted = delayed_variances(stack, parts)
            var[sl], ok[sl], est[sl] = w[0, :, 0], accepted[:, 0], stack.error

        run_blocks(run, range(0, N, chunk), jobs)
    # a law the assembly residualises (k/c at or above FAST_RATE) has fewer states there:
    # the batch template does not apply, the robust path (its own assembly) does
    from ..dampers.reduction import FAST_RATE

    ok &= k / c < FAST_RATE
    warned = ok & (accuracy_verdict(est, policy) == 1)
    with counted_accuracy_warnings() as held:  # one warning per robust configuration
        for i in np.flatnonzero(~ok):  # the robust path, one configuration at a time
            var[i] = _robust(t, float(k[i]), float(c[i]), float(alpha[i]),
                             OperatingPoint(speed_ms[i:i + 1], spec, weighting))
    warn_accuracy(int(warned.sum()) + len(held), N, policy)
    return var, ~ok


def _robust(t, k, c, alpha, point: OperatingPoint):
    """Weighted variances of one configuration at the one speed of ``point`` by the
    per-configuration route: its own assembly (the layout's model) and
    :class:`ComfortModel` (the closed form on a stack of one, else Gramian + ``expm``,
    with the exact method's error estimate)."""
    law = Maxwell(k, c)
    try:
        return ComfortModel(t.layout.model(law, alpha), weighting=point.weighting
                            ).variances_at(point)[0][0]
    except NumericalAccuracyError as exc:
        raise NumericalAccuracyError(
            f"configuration k={k:g}, c={c:g}, alpha={math.degrees(alpha):g} deg at "
            f"{float(point.speeds[0]) * 3.6:g} km/h: {exc}") from None


@renamed_keywords(workers="jobs")
@one_blas_thread  # many small matrices: BLAS threads would only contend
def nmv_many(
    speed_kmh,
    k=1e7,
    c=5e5,
    alpha_deg=10.0,
    *,
    anti_yaw=True,
    vehicle=None,
    track="low",
    index: str = "nmv",
    jobs: int = 1,
    full: bool = False,
) -> np.ndarray:
    """A ride index of a vehicle for many Maxwell anti-yaw damper configurations.

    Array arguments broadcast against each other; every configuration may differ.

    Parameters
    ----------
    speed_kmh : array_like
        km/h, in (0, 600].
    k, c : array_like
        Maxwell stiffness (N/m) and damping (N s/m), finite > 0.
    alpha_deg : array_like
        Mounting angle, degrees in ``[0, 90]``.
    anti_yaw : array_like of bool
        ``False``: that configuration has no anti-yaw dampers (``k, c, alpha`` ignored).
    vehicle : Vehicle, VehicleParameters, callable or None
        The vehicle (Table 2's by default). A :class:`~ayd_ss.Vehicle` (e.g.
        ``ayd_ss.load_vehicle("manchester")``, or one with ``Carbody(bending_modes=0..4)``
        or other points) gives its parameters, carbody modes, points, wheelsets and
        distances; **its own anti-yaw damper and angle are replaced** by the Maxwell
        ``(k, c, alpha_deg)`` of each configuration. A VehicleParameters is the paper's
        layout with these parameters. A callable ``describe(law, alpha_rad) ->
        VehicleDescription`` gives any other layout (:class:`DescribedLayout`, e.g. three
        bogies). See :func:`as_layout`.
    track : str, float or spectrum
        As :func:`ayd_ss.nmv`. Spectra without the ORE second-order form (FRA,
        tabulated) are computed configuration by configuration by the robust path.
    index : str
        ``"nmv"`` (NMV_z); any name of ``ayd_ss.comfort.indices.RIDE_INDICES`` when that
        registry is installed (:func:`index_names`), with the index's own weighting.
    jobs : int
        Threads (1 = this thread only). ``workers`` is its deprecated former name.
    full : bool
        Deprecated: ``True`` returns ``nmv_many_result(...)`` (a :class:`BatchResult`)
        instead of the array; call :func:`nmv_many_result`.

    Returns
    -------
    ndarray (..., npoints)
        Trailing axis: the vehicle's points in description order (C, B1, B2 for the
        default points; :attr:`BatchResult.points` names them). Equal to
        :func:`ayd_ss.nmv` / :class:`~ayd_ss.comfort.model.ComfortModel` configuration by
        configuration (to about 1e-12 relative).

    Raises
    ------
    ValueError
        Naming the first argument out of range, or for a ``vehicle`` with a nonlinear
        damper (its linear model depends on the speed and the track: use
        :func:`ayd_ss.evaluate` for it).
    NumericalAccuracyError
        Naming the first configuration whose result neither the closed form nor its
        per-configuration route can vouch for (error estimate above
        ``ayd_ss.options.get_options().accuracy_limit``).

    Warns
    -----
    NumericalAccuracyWarning
        Once, counting the configurations whose error estimate is within a factor 10 of
        that tolerance.

    Examples
    --------
    >>> import numpy as np
    >>> from ayd_ss import nmv, nmv_many
    >>> v = nmv_many(300.0, k=[5e6, 1e7, 5e7], c=5e5)
    >>> v.shape
    (3, 3)
    >>> bool(abs(v[1, 0] / nmv(300.0, k=1e7, c=5e5).center - 1) < 1e-9)
    True

    Another vehicle: the Manchester coach (rigid carbody) with the dampers of each row.

    >>> from ayd_ss import load_vehicle
    >>> v = nmv_many(200.0, k=[1e7, 2e7], c=5e5, vehicle=load_vehicle("manchester"))
    >>> v.shape
    (2, 3)
    """
    if full:
        warnings.warn("nmv_many(full=True) is deprecated: use nmv_many_result(...), which "
                      "returns a BatchResult", DeprecationWarning,
                      stacklevel=4)  # the caller, past the two decorators
        return nmv_many_result(speed_kmh, k, c, alpha_deg, anti_yaw=anti_yaw,
                               vehicle=vehicle, track=track, index=index, jobs=jobs)
    return nmv_many_result(speed_kmh, k, c, alpha_deg, anti_yaw=anti_yaw, vehicle=vehicle,
                           track=track, index=index, jobs=jobs).values


@renamed_keywords(workers="jobs")
def nmv_many_result(
    speed_kmh,
    k=1e7,
    c=5e5,
    alpha_deg=10.0,
    *,
    anti_yaw=True,
    vehicle=None,
    track="low",
    index: str = "nmv",
    jobs: int = 1,
) -> BatchResult:
    """:func:`nmv_many` with the weighted RMS and the configurations that fell back.

    Parameters
    ----------
    speed_kmh, k, c, alpha_deg, anti_yaw, vehicle, track, index, jobs
        As :func:`nmv_many`.

    Returns
    -------
    BatchResult
        ``values`` (..., npoints) as :func:`nmv_many`, ``rms``, ``fallback``, ``points``.

    Examples
    --------
    The Manchester coach (rigid carbody) with the dampers of each row:

    >>> from ayd_ss import load_vehicle
    >>> res = nmv_many_result(200.0, k=[1e7, 2e7], c=5e5,
    ...                       vehicle=load_vehicle("manchester"))
    >>> res.values.shape, res.points, res.n_fallback
    ((2, 3), ('C', 'B1', 'B2'), 0)
    """
    weighting, from_rms = _index(index)
    if weighting not in WEIGHTINGS:  # pragma: no cover - registry consistency
        raise ValueError(f"index {index!r} needs weighting {weighting!r}, not available")
    jobs = positive_int("jobs", jobs)
    point, sp_shape = _speeds_kmh(speed_kmh, track, weighting)
    kk = _checked("k", k, 0.0, math.inf, True, "finite values > 0 (N/m)")
    cc = _checked("c", c, 0.0, math.inf, True, "finite values > 0 (N s/m)")
    al = _checked("alpha_deg", alpha_deg, 0.0, 90.0, False, "angles in [0, 90] deg")
    ay = np.asarray(anti_yaw)
    if ay.dtype != bool:
        raise ValueError(f"anti_yaw={anti_yaw!r} is not allowed: expected booleans")
    refuse_nonlinear(vehicle, "nmv_many", BATCH_INSTEAD)
    layout = as_layout(vehicle)
    v_ms = point.speeds.reshape(sp_shape)
    shape = np.broadcast_shapes(sp_shape, kk.shape, cc.shape, al.shape, ay.shape)
    v_ms, kk, cc, al, ay = (np.broadcast_to(x, shape).ravel()
                            for x in (v_ms, kk, cc, al, ay))
    t = maxwell_batch(layout)
    var = np.empty((len(v_ms), len(t.points)))
    fb = np.zeros(len(v_ms), bool)
    if ay.any():
        var[ay], fb[ay] = batch_variances(v_ms[ay], kk[ay], cc[ay], np.radians(al[ay]),
                                          vehicle=layout, track=point.spectrum,
                                          weighting=weighting, jobs=jobs)
    if not ay.all():  # no dampers: one vehicle, batched over speeds
        m = _no_damper_model(t, weighting, get_options())
        var[~ay] = m.variances_at(OperatingPoint(v_ms[~ay], point.spectrum, weighting))[0]
    rms = np.sqrt(var)
    values = from_rms(rms).reshape(shape + (len(t.points),))
    return BatchResult(values, rms.reshape(values.shape), fb.reshape(shape), t.points,
                       index, weighting)


def _no_damper_model(family: PlantFamily, weighting: str, policy) -> ComfortModel:
    """The family's vehicle without anti-yaw dampers, prepared for ``weighting`` under
    ``policy``: kept by the family (per weighting and policy), so it goes with it."""
    return owned(family, "_no_damper", (weighting, policy), lambda: ComfortModel(
        family.layout.model(None, 0.0), weighting=weighting, policy=policy))
