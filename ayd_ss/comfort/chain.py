"""The full comfort chain as one state-space system: track -> delays -> vehicle -> Wab.

``comfort_chain`` returns it as a python-control system joined by named signals
(white noise ``w`` -> ``eta, eta_dot`` -> ``z_w1.., zdot_w1..`` -> ``a_C, a_B1, ...``
-> ``aw_C, aw_B1, ...``; one signal per wheelset and output point of the vehicle's
description), for Bode plots and inspection. ``chain_matrices`` builds the same matrices
with numpy from the :class:`~ayd_ss.comfort.plant.Plant` for the ``"pade"`` comfort method;
a test holds them equal.
"""

from __future__ import annotations

import numpy as np

from .._lazy import control as ct
from .._units import kmh_to_ms
from .._validation import one_of
from ..excitation.delays import PadeSettings, wheelset_delay_matrices, wheelset_delays
from ..excitation.track import TrackSpectrum, track_spectrum
from ..model.elements import VehicleDescription
from ..model.vehicle import Vehicle
from ..weighting.filters import WEIGHTINGS, wab
from .plant import Plant, as_plant

__all__ = ["comfort_chain", "chain_matrices", "track_transfer", "CHAIN_OUTPUTS"]


def _outputs(points) -> list[str]:
    return [f"aw_{p}" for p in points] + [f"a_{p}" for p in points]


CHAIN_OUTPUTS = _outputs(["C", "B1", "B2"])
"""Outputs of the reference chain: weighted then unweighted accelerations (m/s^2)."""


def chain_matrices(model, speed: float, track, pade: PadeSettings):
    """Numpy matrices of the Padé comfort chain at ``speed`` (m/s).

    Parameters
    ----------
    model : ComfortModel
        Supplies the plant (``model.plant``) and the weighting filter (``model.wab``).
    speed : float
        m/s.
    track : spectrum
        With ``shaping_matrices(speed)`` (outputs ``eta, eta_dot``), or
        ``rate_shaping_matrices(speed)`` (output ``eta_dot``; the chain then delays the
        rate and drives the plant's rate form, :meth:`Plant.rate_form`).
    pade : PadeSettings

    Returns
    -------
    A, B, C, D : ndarray
        Input: unit white noise ``w``. Outputs: weighted then unweighted accelerations.
    states : list of str
    """
    plant: Plant = model.plant
    rate = hasattr(track, "rate_shaping_matrices")
    mats = track.rate_shaping_matrices(speed) if rate else track.shaping_matrices(speed)
    At, Bt, Ct, _ = (np.atleast_2d(np.asarray(x, dtype=float)) for x in mats)
    nw = plant.nw
    Ad, Bd, Cd, Dd = (np.asarray(x, dtype=float)
                      for x in wheelset_delay_matrices(plant.delays(speed), pade))
    if rate:
        # delay eta_dot itself: input u = eta_dot, outputs y_j = delayed eta_dot
        r = plant.rate_form()
        Av, Bv, Ca, Da = r.A, r.B, r.C, r.D
        Bd, Cd, Dd = Bd[:, :1], Cd[:nw], Dd[:nw, :1]
    else:
        Av, Bv, Ca, Da = plant.A, plant.B, plant.Ca, plant.Da
    Aw, Bw, Cw, _ = model.wab
    nt, nd, nv, nwb = At.shape[0], Ad.shape[0], Av.shape[0], Aw.shape[0]
    npt = Ca.shape[0]
    N = nt + nd + nv + npt * nwb
    A = np.zeros((N, N))
    st, sd, sv = slice(0, nt), slice(nt, nt + nd), slice(nt + nd, nt + nd + nv)
    A[st, st] = At
    A[sd, st] = Bd @ Ct
    A[sd, sd] = Ad
    # z = Cd xd + Dd Ct xt feeds the vehicle
    Zx = np.zeros((Cd.shape[0], N))
    Zx[:, st] = Dd @ Ct
    Zx[:, sd] = Cd
    A[sv] += Bv @ Zx
    A[sv, sv] += Av
    acc = Da @ Zx
    acc[:, sv] += Ca
    C = np.zeros((2 * npt, N))
    for p in range(npt):
        sw = slice(nt + nd + nv + p * nwb, nt + nd + nv + (p + 1) * nwb)
        A[sw] += np.outer(Bw[:, 0], acc[p])
        A[sw, sw] += Aw
        C[p, sw] = Cw[0]
    C[npt:] = acc
    B = np.zeros((N, 1))
    B[st] = Bt
    states = ([f"track_x{i + 1}" for i in range(nt)] + [f"pade_x{i}" for i in range(nd)]
              + list(plant.states)
              + [f"wab_{p}_x{i}" for p in plant.points for i in range(nwb)])
    return A, B, C, np.zeros((2 * npt, 1)), states


def comfort_chain(
    vehicle: Vehicle | VehicleDescription | Plant | None = None,
    speed_kmh: float = 300.0,
    *,
    track: str | float | TrackSpectrum = "low",
    pade: PadeSettings | None = None,
    weighting: str = "en12299",
) -> ct.InterconnectedSystem:
    """The chain from unit white noise to the weighted accelerations, as one system.

    The shaping filter, the Padé wheelset delays, the vehicle and one ``Wab`` per point
    in series, joined by named signals with :func:`control.interconnect`.

    Parameters
    ----------
    vehicle : Vehicle, VehicleDescription or Plant, optional
        Defaults to ``Vehicle()``; any number of wheelsets and points.
    speed_kmh : float
        km/h, in (0, 600].
    track : str, float or TrackSpectrum
        A spectrum with ``shaping_filter(speed)`` (outputs ``eta``, ``eta_dot``).
    pade : PadeSettings, optional
    weighting : str
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS`.

    Returns
    -------
    control.LinearICSystem
        Input ``w``; outputs ``aw_<point>`` (weighted, m/s^2) then ``a_<point>``
        (unweighted) for every output point.

    Examples
    --------
    >>> import control as ct
    >>> from ayd_ss import comfort_chain
    >>> sys = comfort_chain(speed_kmh=300.0)
    >>> sys.input_labels, sys.output_labels[:3]
    (['w'], ['aw_C', 'aw_B1', 'aw_B2'])
    >>> resp = ct.frequency_response(sys[0, 0], [1.0, 10.0])
    """
    plant = as_plant(vehicle if vehicle is not None else Vehicle())
    speed = kmh_to_ms(speed_kmh)
    spec = track_spectrum(track)
    settings = pade or PadeSettings()
    weighting = one_of("weighting", weighting, WEIGHTINGS)
    points = plant.points
    blocks = [spec.shaping_filter(speed),
              wheelset_delays(plant.delays(speed), settings, wheelsets=plant.wheelsets),
              plant.system()]
    for p in points:
        blocks.append(wab(weighting, input=f"a_{p}", output=f"aw_{p}", prefix=f"wab_{p}"))
    outs = _outputs(points)
    return ct.interconnect(blocks, inplist=["w"], outlist=outs, inputs=["w"], outputs=outs,
                           name="comfort_chain")


def track_transfer(
    vehicle: Vehicle | VehicleDescription | Plant | None = None,
    speed_kmh: float = 300.0,
    *,
    pade: PadeSettings | None = None,
) -> ct.StateSpace:
    """Carbody acceleration per unit track irregularity, with Padé wheelset delays.

    ``H_p(s) = sum_j e^{-s tau_j} (H_z,pj(s) + s H_zdot,pj(s))``: the delays and the vehicle
    in series, driven by the irregularity ``eta`` under the leading wheelset alone. The rate
    input ``eta_dot`` of the delay chain is eliminated exactly: the chain is strictly proper
    from ``eta_dot``, so with ``xi = x - B_rate eta`` it needs ``eta`` only.

    Parameters
    ----------
    vehicle : Vehicle, VehicleDescription or Plant, optional
        Defaults to ``Vehicle()``.
    speed_kmh : float
        km/h, in (0, 600].
    pade : PadeSettings, optional

    Returns
    -------
    control.StateSpace
        Input ``eta`` (m); outputs ``a_<point>`` (m/s^2) for every output point.

    Raises
    ------
    ValueError
        If the vehicle feeds the wheelset rates straight through to an acceleration (a
        law with a mass-like term between track and carbody): its response to ``eta`` is
        then improper and has no state-space form. Use
        :meth:`ayd_ss.ComfortModel.track_response` (exact delays, frequency response) or
        ``ComfortModel.psd`` instead.

    Examples
    --------
    >>> import control as ct, numpy as np
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.comfort.chain import track_transfer
    >>> H = track_transfer(Vehicle(damper=None), 200.0)
    >>> H.input_labels, H.output_labels
    (['eta'], ['a_C', 'a_B1', 'a_B2'])
    """
    plant = as_plant(vehicle if vehicle is not None else Vehicle())
    speed = kmh_to_ms(speed_kmh)
    Ad, Bd, Cd, Dd = (np.asarray(x, dtype=float)
                      for x in wheelset_delay_matrices(plant.delays(speed),
                                                       pade or PadeSettings()))
    Av, Bv, Ca, Da = plant.A, plant.B, plant.Ca, plant.Da
    nd, nv = Ad.shape[0], Av.shape[0]
    # delays (inputs eta, eta_dot) then the vehicle
    A = np.block([[Ad, np.zeros((nd, nv))], [Bv @ Cd, Av]])
    B = np.vstack([Bd, Bv @ Dd])
    C = np.hstack([Da @ Cd, Ca])
    D = Da @ Dd
    if np.any(D[:, 1] != 0):
        raise ValueError(
            "vehicle= is not allowed here: it feeds the wheelset rates straight through to "
            "the accelerations, so its response to eta alone is improper (no state-space "
            "form); use ComfortModel(vehicle).track_response(omega, taus) or "
            "ayd_ss.acceleration_psd instead")
    b_eta, b_rate = B[:, :1], B[:, 1:2]
    states = [f"pade_x{i}" for i in range(nd)] + list(plant.states)
    return ct.ss(A, A @ b_rate + b_eta, C, C @ b_rate + D[:, :1], inputs=["eta"],
                 outputs=[f"a_{p}" for p in plant.points], states=states,
                 name="track_transfer")
