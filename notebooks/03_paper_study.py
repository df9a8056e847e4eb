# %% [markdown]
# # 03 — The paper's study: comfort against speed, and the optimal damping
#
# Dumitriu & Stănică evaluate the comfort index $N_{MV,z}$ at the carbody centre C and
# above the bogies (B1 front, B2 rear) for a grid of anti-yaw damper stiffnesses $k$ and
# dampings $c$, at speeds up to 350 km/h on a low-quality track, and tabulate the
# damping that minimises $N_{MV}$ at 300 km/h (their Table 3). This notebook reproduces
# both with `sweep` and `table3`, on a grid small enough to run in seconds, and
# explains the dips of $N_{MV}$ against speed.

# %%
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from ayd_ss.studies.optimum import TABLE3_K, table3
from ayd_ss.studies.sweep import sweep

# %% [markdown]
# ## 1. The sweep
#
# `sweep` evaluates every combination of speed, $k$ and $c$ (exact delays) and returns an
# `xarray.Dataset` with labelled dimensions and units. `jobs=1` keeps the work in this
# process; for big grids the default process pool, or a dask cluster, spreads it out.

# %%
speeds = np.arange(20.0, 352.0, 2.0)  # km/h
ks = [5e6, 1e7, 5e7]  # N/m
cs = [1e5, 5e5, 1e6]  # N s/m
ds = sweep(speeds, k=ks, c=cs, jobs=1, progress=False)
ref = sweep(speeds, anti_yaw=False, jobs=1, progress=False)  # no anti-yaw dampers
assert (ds.status == "ok").all() and (ref.status == "ok").all()
ds

# %% [markdown]
# ## 2. Geometric filtering: why $N_{MV}$ dips at some speeds
#
# The four wheelsets meet the same irregularity $\eta$ at different times. The front and
# rear bogies see it $2a_c/V$ apart, so a **symmetric** carbody mode (bounce, bending),
# driven by the sum of the two bogies' forces, is excited by
#
# $$\eta(t) + \eta(t - L/V) \;\longrightarrow\; \left|1 + e^{-j\omega L/V}\right|
#   = 2\left|\cos\frac{\pi f L}{V}\right|, \qquad L = 2a_c = 19\ \text{m},$$
#
# which vanishes when $fL/V = n + \tfrac12$. An **antisymmetric** mode (pitch), driven by
# the difference, sees $2|\sin(\pi fL/V)|$ and vanishes when $fL/V = n$. The same holds
# within each bogie with $L = 2a_b = 2.56$ m (its bounce follows the sum of its two
# wheelsets). So a symmetric mode of frequency $f_m$ is hardly excited at the speeds
#
# $$V_n = \frac{f_m L}{n + \tfrac12}, \qquad n = 0, 1, 2, \dots$$
#
# and most strongly excited at $V = f_m L / n$. For bending ($f_m \approx 8$ Hz) and
# $L = 19$ m this gives dips at 219, 156, 122, 100 km/h and a maximum near 274 km/h; the
# damped, coupled modes make the real dips shallower and a little shifted. The dampers
# raise the bending frequency (8.6 Hz for the reference damper), which moves its dips up
# in proportion.

# %%
f_bounce, f_bending = 1.17, 8.0  # Hz, carbody modes without anti-yaw dampers
L_pivot, L_wheelbase = 19.0, 2.56  # m
vmin, vmax = speeds.min(), speeds.max()


def filtering_speeds(f_mode, L):
    v = [3.6 * f_mode * L / (n + 0.5) for n in range(40)]
    return [x for x in v if vmin <= x <= vmax]


dips = {
    "bounce, pivots 19 m": (filtering_speeds(f_bounce, L_pivot), "C0", ":"),
    "bending, pivots 19 m": (filtering_speeds(f_bending, L_pivot)[:4], "C3", ":"),
    "bending, wheelbase 2.56 m": (filtering_speeds(f_bending, L_wheelbase),
                                  "C2", "-."),
}
for label, (v, _, _) in dips.items():
    at = ", ".join(f"{x:.0f}" for x in v)
    print(f"{label:26s}: excitation vanishes at {at} km/h")

V = np.linspace(vmin, vmax, 2000) / 3.6  # m/s
fig, ax = plt.subplots(figsize=(10, 3.5))
for f_mode, name in ((f_bounce, "bounce 1.17 Hz"), (f_bending, "bending 8 Hz")):
    pivot = np.abs(np.cos(np.pi * f_mode * L_pivot / V))
    wheelbase = np.abs(np.cos(np.pi * f_mode * L_wheelbase / V))
    ax.plot(V * 3.6, pivot * wheelbase, label=f"{name}")
ax.set_xlabel("speed (km/h)")
ax.set_ylabel(r"$|\cos(\pi f L_{pivot}/V)\,\cos(\pi f L_{wb}/V)|$ (-)")
ax.set_title("filtering factor of a symmetric carbody mode (1 = no filtering)")
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()

# %% [markdown]
# ## 3. $N_{MV}$ against speed (the paper's Figs 10–12)
#
# Rows: the three points; columns: the damper stiffness $k$; one curve per damping $c$,
# and the vehicle without anti-yaw dampers (black, dashed). The vertical lines are the
# filtering speeds above.

# %%
points = [("center", "C"), ("front", "B1"), ("rear", "B2")]
fig, axes = plt.subplots(3, 3, figsize=(15, 11), sharex=True, sharey="row")
for i, (_point, plabel) in enumerate(points):
    no_ayd = ref.nmv.sel(point=plabel).squeeze()
    for j, k in enumerate(ks):
        ax = axes[i, j]
        for v, color, ls in dips.values():
            for x in v:
                ax.axvline(x, color=color, ls=ls, lw=0.9, alpha=0.8)
        ax.plot(speeds, no_ayd, "k--", lw=1.2, label="no anti-yaw dampers")
        for c in cs:
            ax.plot(speeds, ds.nmv.sel(k=k, c=c, point=plabel).squeeze(), lw=1.2,
                    label=f"c = {c:.0e} N s/m")
        ax.set_title(f"{plabel}, k = {k:.0e} N/m")
        ax.grid(alpha=0.3)
        if j == 0:
            ax.set_ylabel(rf"$N_{{MV,z}}$ at {plabel} (-)")
        if i == 2:
            ax.set_xlabel("speed (km/h)")
handles = axes[0, 0].get_legend_handles_labels()
lines = [plt.Line2D([], [], color=col, ls=ls) for _, col, ls in dips.values()]
axes[0, 0].legend(handles[0] + lines, handles[1] + list(dips), fontsize=7,
                  loc="upper left")
fig.tight_layout()

# %% [markdown]
# The local minima of the no-damper curves, next to the predicted filtering speeds. At
# the centre C only the symmetric modes matter (pitch has a node there), so the match is
# closest; above the bogies pitch fills in some of the dips.

# %%
for _point, plabel in points:
    y = ref.nmv.sel(point=plabel).squeeze().values
    i = np.flatnonzero((y[1:-1] < y[:-2]) & (y[1:-1] < y[2:])) + 1
    print(f"{plabel:2s}: local minima of NMV without dampers at",
          ", ".join(f"{speeds[j]:.0f}" for j in i), "km/h")

# %% [markdown]
# ## 4. Table 3: the damping that minimises $N_{MV}$ at 300 km/h
#
# For each $k$ and each point, `table3` brackets the minimum of $N_{MV}(c)$ on a log grid
# and refines it with a bounded Brent search on $\log c$ (1 % in $c$). A stiffer damper
# needs more damping to reach its optimum, and gives a lower minimum. A Maxwell damper
# dissipates most per cycle at $\omega = k/c$, so the optimum should be of the order of
# $c \approx k/\omega_{bending}$ (printed below the table). Then $N_{MV}$ against $c$ at
# 300 km/h (the paper's Fig. 14), with the optima marked: too much damping turns the
# damper into a stiff link and can make comfort worse than without it.

# %%
t3 = table3(TABLE3_K, speed_kmh=300.0, alpha_deg=10.0)
display(Markdown(t3.to_markdown()))
omega_b = 2 * np.pi * f_bending  # rad/s
print("k / omega_bending (N s/m):", ", ".join(f"{k / omega_b:.2g}" for k in TABLE3_K))

# %%
c_grid = np.logspace(4, 7, 49)  # N s/m
fine = sweep([300.0], k=list(TABLE3_K), c=c_grid, jobs=1, progress=False)
base = sweep([300.0], anti_yaw=False, jobs=1, progress=False)
fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
for ax, (_point, plabel) in zip(axes, points):
    for k, color in zip(TABLE3_K, ["C0", "C1", "C2"]):
        ax.semilogx(c_grid, fine.nmv.sel(k=k, point=plabel).squeeze(), color=color,
                    label=f"k = {k:.0e} N/m")
        opt = next(r for r in t3.rows if r.k == k and r.point == plabel)
        ax.plot(opt.c, opt.nmv, "o", color=color)
    ax.axhline(float(base.nmv.sel(point=plabel).squeeze()), color="k", ls="--", lw=1,
               label="no anti-yaw dampers")
    ax.set_title(f"{plabel}, 300 km/h (dots: Table 3 optima)")
    ax.set_xlabel("anti-yaw damper damping c (N s/m)")
    ax.set_ylabel(rf"$N_{{MV,z}}$ at {plabel} (-)")
    ax.grid(True, which="both", alpha=0.3)
axes[0].legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# **What to take away.** At low and moderate speeds geometric filtering shapes the
# curves; the largest gains from the anti-yaw dampers come near 300 km/h, where the
# bending mode is excited most. A stiff damper with too much damping can be worse than
# none. The optimal $c$ depends on $k$ and on the point of the carbody, so a single
# damper setting is a compromise.
