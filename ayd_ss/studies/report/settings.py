"""The report's settings: its grids, the paper's study constants and the files it writes."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...excitation.track import TRACK_QUALITY
from ..optimum import TABLE3_K

TRACK = "low"
A_LOW = TRACK_QUALITY[TRACK]
K3 = TABLE3_K  # the k values of Figs 3-5, 10-12, 14
C3 = (1e5, 5e5, 1e6)  # the c values of Figs 3-5, 10-13, 15
K6 = (1e6, 5e6, 1e7, 5e7, 1e8)  # the k values of Fig. 6

FIGURES = {
    "fig03_psd_C.png": "Fig. 3", "fig04_psd_B1.png": "Fig. 4", "fig05_psd_B2.png": "Fig. 5",
    "fig06_eigenfrequencies.png": "Fig. 6", "fig07_psd_k.png": "Fig. 7",
    "fig08_psd_c.png": "Fig. 8", "fig09_psd_alpha.png": "Fig. 9",
    "fig10_nmv_speed_C.png": "Fig. 10", "fig11_nmv_speed_B1.png": "Fig. 11",
    "fig12_nmv_speed_B2.png": "Fig. 12", "fig13_nmv_reduction.png": "Fig. 13",
    "fig14_nmv_vs_c.png": "Fig. 14", "fig15_alpha_effect.png": "Fig. 15",
}
"""Figure files the report writes, and the paper's figure each reproduces. For a vehicle
with other points than C, B1, B2, Figs 3-5 and 10-12 become one file per point
(``fig03_psd_<point>.png``, ``fig10_nmv_speed_<point>.png``)."""

USER_FIGURES = {"fig16_user_damper_nmv.png": "Fig. 16 (user damper)",
                "fig17_user_damper_psd.png": "Fig. 17 (user damper)"}
"""Extra figures written when ``build_report(damper=...)`` is given a damper model."""

LATERAL_FIGURES = {"fig18_stability_comfort.png": "Fig. 18 (stability-comfort trade-off)"}
"""Beyond the paper, full report of the reference vehicle: the anti-yaw damper's design map
(critical speed of the lateral model against NMV_z)."""

LAYOUT_FIGURE = {"fig00_model_layout.png": "Model layout"}
"""The side view of the report's own vehicle (:meth:`ayd_ss.Vehicle.plot_layout`), shown at
the top of the report."""

BLOW_OFF_FIGURE = {"fig19_blow_off.png": "Fig. 19 (blow-off velocity)",
                   "fig20_hunting_bifurcation.png": "Fig. 20 (hunting bifurcation)"}
"""Beyond the paper, report of the reference vehicle: NMV_z and the hunting speed against the
blow-off velocity of nonlinear anti-yaw dampers (:mod:`ayd_ss.studies.blow_off_study`)."""

BLOW_OFF_TABLES = ("blow_off.csv", "blow_off.md")
BLOW_OFF_DATA = "blow_off_study.json"

DESIGN_MAP_POINTS = 11
"""Points per axis of the Fig. 18 design map (log grids of k and c): fine enough for smooth
contours of NMV_z and of the critical speed (5 gave jagged ones)."""

DESIGN_MAP_STEP_KMH = 10.0
"""Bracketing step of the map's critical-speed searches (each bracket is then solved to
1e-4 m/s): a window of instability narrower than the step can be missed, which the figure's
contours tolerate; ``ayd-ss stability`` scans finer."""

DATA_FILES = ("psd_k_c.nc", "psd_no_ayd.nc", "psd_k.nc", "psd_c.nc", "psd_alpha.nc",
              "modal_k_c.nc", "nmv_speed_k_c_alpha.nc", "nmv_speed_no_ayd.nc",
              "nmv_vs_c_300kmh.nc", "nmv_speed_user_damper.nc", "psd_user_damper.nc",
              BLOW_OFF_DATA)
TABLE_FILES = ("eigenfrequencies.csv", "eigenfrequencies.md", "table3.csv", "table3.md",
               *BLOW_OFF_TABLES)
INDEX_FILES = ("report.md", "report.html")
MANIFEST = ".ayd_ss-report.json"
"""The report's list of the files it owns (relative to the output directory)."""

PARAMETERS = {
    "mc": ("carbody mass", "kg"), "Jc": ("carbody pitch inertia", "kg m^2"),
    "mb": ("bogie suspended mass", "kg"), "Jb": ("bogie pitch inertia", "kg m^2"),
    "EI": ("carbody bending stiffness", "N m^2"), "Lc": ("carbody length", "m"),
    "ac": ("half the bogie pivot spacing", "m"), "ab": ("half the bogie wheelbase", "m"),
    "h": ("neutral fibre to anti-yaw damper brackets", "m"),
    "b": ("bracket to secondary-suspension point", "m"),
    "k_secondary_bogie": ("secondary stiffness per bogie (2 kzc)", "N/m"),
    "c_secondary_bogie": ("secondary damping per bogie (2 czc)", "N s/m"),
    "k_primary_bogie": ("primary stiffness per bogie (4 kzb)", "N/m"),
    "c_primary_bogie": ("primary damping per bogie (4 czb)", "N s/m"),
    "mm": ("bending modal mass (- : from EI, mc, Lc)", "kg"),
    "km": ("bending modal stiffness (- : from EI, mc, Lc)", "N/m"),
    "cm": ("bending modal damping", "N s/m"),
}
"""Readable name and unit of each :class:`~ayd_ss.model.parameters.VehicleParameters` field
(the report's parameter table)."""

PER_POINT = ("fig03_psd_{}.png", "fig10_nmv_speed_{}.png")
LEGACY_POINTS = {"center": "C", "front": "B1", "rear": "B2"}  # Table 3 row names


@dataclass(frozen=True)
class ReportSettings:
    """Grids of the report.

    Attributes
    ----------
    speed_step_kmh : float
        Step of the NMV-versus-speed figures (2 km/h or finer shows the geometric-filtering
        dips).
    speed_range_kmh : (float, float)
        First and last speed, km/h.
    f_step_hz : float
        Frequency step of the PSD figures (0-20 Hz).
    n_c : int
        Points of the logarithmic ``c`` grids of Figs 6 and 14.
    dpi : int
    figures : bool
        Draw the PNG figures (drawing is most of a coarse report's time).
    data : bool
        Write the sweep datasets to ``data/*.nc`` (a NetCDF-4 file costs about 0.1 s).
    blow_off_v0 : tuple of float
        Blow-off velocities of the blow-off study (m/s); empty: no blow-off section.
    blow_off_k_s, blow_off_c1, blow_off_c2 : float
        The nonlinear dampers' series stiffness (N/m) and dashpot slopes below and above
        the blow-off velocity (N s/m).
    blow_off_speed_kmh : float
        Running speed of the blow-off study's comfort evaluation (km/h).
    blow_off_nmv_limit : float
        Largest acceptable NMV_z at every point (-).
    blow_off_min_hunting_kmh : float
        Required hunting speed for the perturbation (km/h).
    blow_off_perturbation_mm : float
        Lateral perturbation of the hunting speed (mm).
    blow_off_max_force_N : float or None
        Largest acceptable blow-off force ``c1 v0`` (N); None: no cap.
    """

    speed_step_kmh: float = 1.0
    speed_range_kmh: tuple[float, float] = (20.0, 350.0)
    f_step_hz: float = 0.02
    n_c: int = 61
    dpi: int = 110
    figures: bool = True
    data: bool = True
    blow_off_v0: tuple[float, ...] = tuple(float(v) for v in np.geomspace(0.002, 0.1, 9))
    blow_off_k_s: float = 1e7
    blow_off_c1: float = 5e5
    blow_off_c2: float = 5e4
    blow_off_speed_kmh: float = 250.0
    blow_off_nmv_limit: float = 1.6
    blow_off_min_hunting_kmh: float = 400.0
    blow_off_perturbation_mm: float = 3.0
    blow_off_max_force_N: float | None = 15000.0

    @classmethod
    def quick(cls) -> ReportSettings:
        """Coarse grids, no figures, no data files: a smoke test of every computation in
        well under a quarter of the full report's time (not a faithful reproduction); the
        blow-off study at two velocities, one on each side of the knee."""
        return cls(speed_step_kmh=10.0, f_step_hz=0.1, n_c=13, dpi=60, figures=False,
                   data=False, blow_off_v0=(0.005, 0.02))

    def blow_off_kwargs(self) -> dict:
        """The keywords of :func:`ayd_ss.studies.blow_off_study.blow_off_study` besides
        ``v0_values`` (the report's track and mounting angle, alpha = 10 deg)."""
        return {"k_s": self.blow_off_k_s, "c1": self.blow_off_c1, "c2": self.blow_off_c2,
                "speed_kmh": self.blow_off_speed_kmh, "track": TRACK, "alpha_deg": 10.0,
                "nmv_limit": self.blow_off_nmv_limit,
                "min_hunting_speed_kmh": self.blow_off_min_hunting_kmh,
                "perturbation_mm": self.blow_off_perturbation_mm,
                "max_blow_off_force_N": self.blow_off_max_force_N}

    def speeds(self) -> np.ndarray:
        lo, hi = self.speed_range_kmh
        n = int(np.floor((hi - lo) / self.speed_step_kmh + 1e-9)) + 1
        return lo + self.speed_step_kmh * np.arange(n)

    def freqs(self) -> np.ndarray:
        n = int(round(20.0 / self.f_step_hz))
        return np.linspace(self.f_step_hz, 20.0, n)  # f = 0 has zero acceleration PSD

    def c_grid(self) -> np.ndarray:
        """The logarithmic ``c`` grid of Figs 6 and 14, N s/m."""
        return np.logspace(4, 7, self.n_c)


@dataclass
class ReportResult:
    """What :func:`build_report` wrote."""

    out_dir: Path
    files: list[Path] = field(default_factory=list)
    captions: dict[str, str] = field(default_factory=dict)
    table3: object = None
    blow_off: object = None
    seconds: float = 0.0
    removed: list[Path] = field(default_factory=list)


def point_file(pattern: str, point: str) -> str:
    """A per-point file name (the point's name made safe for a file name)."""
    return pattern.format("".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in point))


def point_figures(points, names3, pattern) -> list[str]:
    """File names of the per-point figures: the paper's for C, B1, B2, else one per point."""
    if list(points) == ["C", "B1", "B2"]:
        return list(names3)
    return [point_file(pattern, p) for p in points]


def index_labels(index: str) -> dict:
    """Labels of the report's ride index (registry symbol and unit): text, TeX, axis."""
    from ..._validation import one_of
    from ...comfort.indices import RIDE_INDICES

    ix = RIDE_INDICES[one_of("index", index, RIDE_INDICES)]
    head, _, tail = ix.symbol.partition("_")
    tex = f"{head}$_{{{tail}}}$" if tail else ix.symbol
    unit = "" if ix.unit == "-" else f" ({ix.unit})"
    return {"name": ix.name, "text": ix.symbol, "tex": tex, "unit": unit,
            "axis": f"ride index {tex}{unit}", "weighting": ix.weighting,
            "provenance": f"{ix.symbol} ({ix.name}, weighting {ix.weighting}): "
                          f"{ix.description}"}


def damper_text(damper) -> str:
    """A one-line label of a user damper (``"none"`` without one)."""
    from ...dampers.registry import damper_label

    if damper is None:
        return "none"
    try:
        return damper_label(damper)
    except Exception:  # a user StateSpace has no registry label
        return "user StateSpace"
