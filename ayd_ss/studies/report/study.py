"""The report's study: every dataset behind its figures and tables, and nothing drawn.

Each function computes one group of datasets with :func:`ayd_ss.studies.sweep.sweep` (or
the modal analysis, :func:`ayd_ss.table3`, :func:`ayd_ss.studies.design_map.design_map`);
``sw`` holds the sweep's execution keywords (executor, jobs, progress, base vehicle).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..optimum import table3
from ..sweep import sweep
from ..sweep.plan import _configured_vehicle
from .settings import C3, DESIGN_MAP_POINTS, DESIGN_MAP_STEP_KMH, K3, K6, TRACK


@dataclass(frozen=True)
class Mode:
    """One carbody mode of the vehicle without anti-yaw dampers."""

    name: str
    damped_hz: float
    natural_hz: float
    damping_ratio: float


def eigenfrequencies(base) -> list[Mode]:
    """The carbody modes of ``base`` without anti-yaw dampers."""
    from ...model.modal import modal_analysis

    ma = modal_analysis(_configured_vehicle(base, None, 0.0))
    return [Mode(name, m.frequency_hz, m.natural_frequency_hz, m.damping_ratio)
            for name, m in ma.modes.items()]


def psd_sweeps(freqs, sw) -> dict:
    """The PSDs at 300 km/h of Figs 3-5 (``k_c``), 7 (``k``), 8 (``c``), 9 (``alpha``) and
    the vehicle without anti-yaw dampers (``no_ayd``)."""
    kw = dict(psd_f_hz=freqs, nmv=False, track=TRACK, **sw)
    return {
        "psd_k_c": sweep([300.0], k=list(K3), c=list(C3), alpha_deg=10.0, **kw),
        "psd_no_ayd": sweep([300.0], anti_yaw=False, **kw),
        "psd_k": sweep([300.0], k=[1e6, 5e6, 1e7, 5e7, 1e8], c=5e5, alpha_deg=10.0, **kw),
        "psd_c": sweep([300.0], k=1e7, c=[1e5, 5e5, 1e6, 5e6], alpha_deg=10.0, **kw),
        "psd_alpha": sweep([300.0], k=1e7, c=5e5, alpha_deg=[0.0, 5.0, 10.0, 15.0, 20.0],
                           **kw),
    }


def modal_sweep(c_grid, sw):
    """The carbody modes at 300 km/h over ``K6`` x ``c_grid`` (Fig. 6)."""
    return sweep([300.0], k=list(K6), c=c_grid, alpha_deg=10.0, nmv=False, modal=True, **sw)


def speed_sweeps(speeds, index: str, sw):
    """The ride index ``index`` versus speed over the paper's k x c x alpha grid and without
    anti-yaw dampers (Figs 10-13, 15), each index with its own weighting."""
    kw = dict(track=TRACK, index=[index], **sw)
    grid = sweep(speeds, k=list(K3), c=list(C3), alpha_deg=[0.0, 10.0], **kw)
    none = sweep(speeds, anti_yaw=False, **kw)
    return grid, none


def optimum_table(vehicle, default_vehicle: bool):
    """Table 3 for the base vehicle (the one place the report asks for optimal damping)."""
    params = None if default_vehicle else getattr(vehicle, "params", None)
    return table3(K3, speed_kmh=300.0, alpha_deg=10.0, track=TRACK, params=params)


def nmv_versus_c(c_grid, sw):
    """NMV_z at 300 km/h over ``K3`` x ``c_grid`` (Fig. 14)."""
    return sweep([300.0], k=list(K3), c=c_grid, alpha_deg=10.0, track=TRACK, **sw)


def user_damper_sweeps(damper, speeds, freqs, index: str, sw):
    """The user damper's ride index versus speed and its PSD at 300 km/h (Figs 16-17)."""
    user = sweep(speeds, damper=damper, alpha_deg=10.0, track=TRACK, index=[index], **sw)
    psd = sweep([300.0], damper=damper, alpha_deg=10.0, psd_f_hz=freqs, nmv=False,
                track=TRACK, **sw)
    return user, psd


def design_map_data(n: int = DESIGN_MAP_POINTS):
    """The anti-yaw damper's design map (Fig. 18): NMV_z at C at 300 km/h and the critical
    speed of the shipped coach over an ``n`` x ``n`` log grid of the paper's ranges."""
    from ..design_map import design_map

    return design_map(np.geomspace(1e6, 1e8, n), np.geomspace(1e5, 5e6, n), speed_kmh=300.0,
                      point="C", step_kmh=DESIGN_MAP_STEP_KMH)


def blow_off(st):
    """The blow-off study of the paper's coach with the settings' nonlinear dampers
    (:func:`ayd_ss.studies.blow_off_study.blow_off_study`; Fig. 19 and its table)."""
    from ..blow_off_study import blow_off_study

    return blow_off_study(list(st.blow_off_v0), **st.blow_off_kwargs())
