# %% [markdown]
# # 01 — A tour of the vehicle model
#
# `ayd_ss` models the **vertical** vibration of a railway passenger car running on an
# irregular, rigid track (Dumitriu & Stănică, *Appl. Sci.* 10, 8167, 2020). The carbody is
# a free–free Euler–Bernoulli beam (bounce, pitch and first bending), carried by two
# bogies (bounce and pitch) through the secondary suspension; four **anti-yaw dampers**
# join the carbody to the bogies. They are fitted for lateral stability, but because
# their brackets sit $h = 1.6$ m below the carbody's neutral fibre and are slightly
# inclined ($\alpha$), they also act on the vertical motion — which is what this toolkit
# quantifies.
#
# This notebook builds the vehicle, lists its named signals, and looks at its frequency
# response, its poles, how the poles move with the damper parameters, and its mode
# shapes.

# %%
import textwrap

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from ayd_ss import ComfortModel, Vehicle, bending_mode, modal_analysis

# %% [markdown]
# ## 1. Build the vehicle
#
# `Vehicle.from_paper` is the paper's car (Table 2) with **Maxwell** anti-yaw dampers:
# a spring $k$ in series with a dashpot $c$, $Z(s) = kcs/(cs + k)$. The reference damper
# is $k = 10^7$ N/m, $c = 5\cdot10^5$ N s/m, mounted at $\alpha = 10°$. `anti_yaw=False`
# leaves the four dampers out. The object's Jupyter view summarises it.

# %%
veh = Vehicle.from_paper(k=1e7, c=5e5, alpha_deg=10.0)
bare = Vehicle.from_paper(anti_yaw=False)
veh

# %% [markdown]
# `plot_layout` draws the model from the vehicle's own geometry: the carbody with its
# neutral fibre and output points, the bogies, the primary and secondary suspensions and
# the four anti-yaw dampers at the angle $\alpha$, with their brackets at depth $h$ below
# the neutral fibre. Below the whole car, a detail of the front bogie.

# %%
ax = veh.plot_layout()

# %% [markdown]
# ### Named inputs, outputs and states
#
# `veh.system()` is a `control.StateSpace` whose signals carry names:
#
# * **inputs** `z_w1..z_w4` (m) and `zdot_w1..zdot_w4` (m/s): vertical displacement and
#   velocity of each wheelset, i.e. the track irregularity under it. The velocity is an
#   input of its own because the primary suspension is a Kelvin–Voigt element, whose force
#   $k\delta + c\dot\delta$ needs both;
# * **outputs** `a_C, a_B1, a_B2` (m/s²): carbody vertical acceleration at the centre and
#   above the front and rear bogie pivots, and `w_C, w_B1, w_B2` (m), the displacements
#   there;
# * **states**: the seven generalised coordinates $q = [z_c, \theta_c, T_c, z_{b1},
#   \theta_{b1}, z_{b2}, \theta_{b2}]$, their rates, and one internal state per Maxwell
#   damper (`ayd_*_r`: the elongation $r$ of its spring, which carries the force $F = k r$;
#   the dashpot takes up the rest of the damper's elongation).

# %%
sys = veh.system()
for what, labels in (("inputs", sys.input_labels), ("outputs", sys.output_labels),
                     ("states", sys.state_labels)):
    text = f"{what}: {', '.join(labels)}"
    print(textwrap.fill(text, width=86, subsequent_indent="  "))
print(f"{sys.nstates} states with the anti-yaw dampers, "
      f"{bare.system().nstates} without")

# %% [markdown]
# The same vehicle can be assembled from one python-control subsystem per body and per
# connection element with `control.interconnect`; the fast numpy build above and this one
# must agree, which is a check that the named wiring is right.

# %%
ic = veh.interconnect()
print(f"{len(ic.syslist)} subsystems, e.g. {[s.name for s in ic.syslist][:5]}")
A_ic, A_np = np.asarray(ic.A), np.asarray(sys.A)
rel = np.abs(A_ic - A_np).max() / np.abs(A_np).max()
print(f"largest difference in A, relative to max |A|: {rel:.1e}")

# %% [markdown]
# ## 2. Response to the track: Bode plots at C, B1 and B2
#
# All four wheelsets roll over the same irregularity $\eta$, wheelset $j$ meeting it
# $\tau_j = (0,\ 2a_b,\ 2a_c,\ 2a_c + 2a_b)/V$ later. The carbody acceleration per unit
# track displacement is therefore
#
# $$H_p(j\omega) = \frac{a_p}{\eta}(j\omega) = \sum_{j=1}^{4} e^{-j\omega\tau_j}
#   \big(H_{z,pj}(j\omega) + j\omega\, H_{\dot z,pj}(j\omega)\big),$$
#
# evaluated here with the delays exact (no Padé approximation) by
# `ComfortModel.track_response`. The peaks are the carbody modes (rigid modes near
# 1–1.5 Hz, bending near 8 Hz); the deep notches are **geometric filtering**: at some
# frequencies the wheelsets' inputs cancel (notebook 03 derives where). The phase is
# dominated by the transport delays and wraps many times.

# %%
speed_kmh = 300.0
V = speed_kmh / 3.6  # m/s
f = np.logspace(-1, np.log10(30.0), 2000)  # Hz
taus = np.asarray(veh.params.delays(V))
print("wheelset delays tau_j (s):", np.round(taus, 4))

H = {}
cases = (("with anti-yaw dampers", veh), ("without anti-yaw dampers", bare))
for label, vehicle in cases:
    H[label], _ = ComfortModel(vehicle).track_response(2 * np.pi * f, taus)

fig, axes = plt.subplots(2, 3, figsize=(14, 6.5), sharex=True)
for i, point in enumerate(["C", "B1", "B2"]):
    for label, h in H.items():
        axes[0, i].loglog(f, np.abs(h[:, i]), lw=1, label=label)
        axes[1, i].semilogx(f, np.degrees(np.angle(h[:, i])), lw=0.6, label=label)
    axes[0, i].set_title(f"point {point}, {speed_kmh:g} km/h")
    axes[0, i].set_ylabel(rf"$|a_{{{point}}}/\eta|$ ((m/s$^2$)/m)")
    axes[1, i].set_ylabel(rf"phase of $a_{{{point}}}/\eta$ (deg)")
    axes[1, i].set_xlabel("frequency (Hz)")
    axes[0, i].set_ylim(1e-2, 1e4)
    axes[0, i].grid(True, which="both", alpha=0.3)
    axes[1, i].grid(True, alpha=0.3)
axes[0, 0].legend(loc="lower right")
fig.tight_layout()

# %%
# The bending peak (6-12 Hz band) with and without the dampers, per point
band = (f > 6) & (f < 12)
for label, h in H.items():
    peaks = [f"{p}: {np.abs(h[band, i]).max():.1f} at "
             f"{f[band][np.argmax(np.abs(h[band, i]))]:.2f} Hz"
             for i, p in enumerate(["C", "B1", "B2"])]
    print(f"{label}:\n   ", " | ".join(peaks))

# %% [markdown]
# ## 3. Poles of the vehicle
#
# On a rigid track the vehicle is an autonomous linear system; its eigenvalues
# $\lambda$ give each mode's damped frequency $\mathrm{Im}\,\lambda/2\pi$ and damping
# ratio $-\mathrm{Re}\,\lambda/|\lambda|$. `modal_analysis` identifies the three carbody
# modes by their kinetic-energy participation. Without dampers the paper reports bounce
# 1.17 Hz, pitch 1.46 Hz and bending 8 Hz. The dampers act through the lever $h$ on the
# carbody's slope, so they stiffen and damp **pitch** and **bending** much more than
# bounce. The Maxwell dashpots add real eigenvalues (relaxation of each damper).

# %%
modal = {"without anti-yaw dampers": modal_analysis(bare),
         "with anti-yaw dampers": modal_analysis(veh)}
for label, res in modal.items():
    # a Markdown heading, not print(): printed text would come above both tables
    display(Markdown(f"**{label}**"), res)

# %%
fig, ax = plt.subplots(figsize=(9, 5.5))
for (label, res), marker, dx in zip(modal.items(), ["o", "x"], [8, -8]):
    lam = res.eigenvalues
    ax.plot(lam.real, lam.imag, marker, ms=7, mfc="none", ls="none", label=label)
    for name, mode in res.modes.items():
        ax.annotate(f"{name} {mode.frequency_hz:.2f} Hz", (mode.eigenvalue.real,
                    mode.eigenvalue.imag), textcoords="offset points", xytext=(dx, 4),
                    ha="left" if dx > 0 else "right", fontsize=8)
ax.axvline(0, color="k", lw=0.8)
ax.set_xlabel(r"Re $\lambda$ (1/s)")
ax.set_ylabel(r"Im $\lambda$ (rad/s)")
ax.set_title("pole map (the mirror images with Im < 0 are not shown)")
ax.set_ylim(bottom=-2)
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()

# %% [markdown]
# ## 4. Locus of the carbody eigenvalues as the damping $c$ varies
#
# A Maxwell damper is a pure dashpot ($Z \to cs$) when $c \ll k/\omega$ and a pure spring
# ($Z \to k$) when $c \gg k/\omega$. As $c$ goes from small to large, each carbody
# eigenvalue therefore leaves its no-damper position (black star), is damped most at
# some intermediate $c$, and ends where the dampers act as springs $k$ — a stiffer,
# lightly damped mode again. The stiffer the damper ($k$), the larger the excursion. The
# paper's range $c = 10^5$–$5\cdot10^6$ N s/m is drawn bold.

# %%
ks = [5e6, 1e7, 5e7]  # N/m
cs = np.logspace(3, 8, 81)  # N s/m
names = ["bounce", "pitch", "bending"]
loci = {k: {n: np.array([modal_analysis(Vehicle.from_paper(k=k, c=c))[n].eigenvalue
                         for c in cs]) for n in names} for k in ks}
paper = (cs >= 1e5) & (cs <= 5e6)

fig, axes = plt.subplots(1, 3, figsize=(14, 4.5))
for ax, n in zip(axes, names):
    for k, color in zip(ks, ["C0", "C1", "C2"]):
        lam = loci[k][n]
        ax.plot(lam.real, lam.imag / (2 * np.pi), color=color, lw=0.8)
        ax.plot(lam.real[paper], lam.imag[paper] / (2 * np.pi), color=color, lw=2.5,
                label=f"k = {k:.0e} N/m")
        ax.plot(lam.real[-1], lam.imag[-1] / (2 * np.pi), ">", color=color)
    ref = modal["without anti-yaw dampers"][n].eigenvalue
    ax.plot(ref.real, ref.imag / (2 * np.pi), "k*", ms=12, label="no dampers")
    ax.set_title(f"carbody {n}: c from 1e3 to 1e8 N s/m (> = end)")
    ax.set_xlabel(r"Re $\lambda$ (1/s)")
    ax.set_ylabel(r"damped frequency Im $\lambda/2\pi$ (Hz)")
    ax.grid(alpha=0.3)
axes[0].legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# The same data as the paper's Fig. 6: frequency (top) and damping ratio (bottom) of
# each carbody mode against $c$, one curve per $k$.

# %%
fig, axes = plt.subplots(2, 3, figsize=(14, 6.5), sharex=True)
for i, n in enumerate(names):
    for k in ks:
        lam = loci[k][n]
        axes[0, i].semilogx(cs, lam.imag / (2 * np.pi), label=f"k = {k:.0e} N/m")
        axes[1, i].semilogx(cs, -lam.real / np.abs(lam), label=f"k = {k:.0e} N/m")
    for row in (0, 1):
        axes[row, i].axvspan(1e5, 5e6, color="0.9", zorder=0)
        axes[row, i].grid(alpha=0.3)
    axes[0, i].set_title(f"carbody {n} (grey: paper's range of c)")
    axes[0, i].set_ylabel("damped frequency (Hz)")
    axes[1, i].set_ylabel(r"damping ratio $\zeta$ (-)")
    axes[1, i].set_xlabel("anti-yaw damper damping c (N s/m)")
axes[0, 0].legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# ## 5. Carbody mode shapes along the body
#
# The carbody's vertical displacement is
# $w(\xi) = z_c + \xi\,\theta_c + X(\xi)\,T_c$, with $\xi$ measured forward from the
# centre: two **rigid** shapes ($1$ and $\xi$) and the free–free **bending** shape
# $X(\xi)$ (`bending_mode`). The left panel shows these three basis shapes; the others
# show the vehicle's actual bounce, pitch and bending modes, from the eigenvectors of
# `sys.A` (components $z_c, \theta_c, T_c$), each divided by its dominant coordinate
# so that it can be laid over its basis shape. The bogie pivots
# (dotted) lie outboard of the bending nodes, where $X = -0.72$ against $1.24$ at the
# centre: the bogies drive the bending mode through the secondary suspension, and the
# bending vibration is felt above the bogies almost as much as at the centre.

# %%
mode_x = bending_mode(veh.params)
p = veh.params
xi = np.linspace(-p.Lc / 2, p.Lc / 2, 400)  # m
X = mode_x.shape(xi)
i = np.flatnonzero(np.diff(np.sign(X)))
nodes = xi[i] - X[i] * (xi[i + 1] - xi[i]) / (X[i + 1] - X[i])  # linear interpolation
print("bending nodes near xi =", np.round(nodes, 2), "m; pivots at +-", p.ac, "m")


# Each mode's dominant coordinate, and the peak displacement per unit of it (m per unit)
basis = {"bounce": ("zc", 1.0), "pitch": ("thc", p.Lc / 2),
         "bending": ("Tc", np.abs(X).max())}


def carbody_shape(vehicle, name):
    s = vehicle.system()
    res = modal_analysis(vehicle)
    lam, vec = np.linalg.eig(np.asarray(s.A))
    v = vec[:, np.argmin(np.abs(lam - res[name].eigenvalue))]
    zc, thc, tc = (v[s.find_state(q)] for q in ("zc", "thc", "Tc"))
    w = zc + xi * thc + mode_x.shape(xi) * tc
    # In units of the mode's own basis shape: divide by its dominant coordinate
    # (which also removes the eigenvector's arbitrary complex phase).
    coord, peak = basis[name]
    return (w / (v[s.find_state(coord)] * peak)).real


fig, axes = plt.subplots(1, 4, figsize=(16, 3.8), sharey=True)
axes[0].plot(xi, np.ones_like(xi), label="bounce: 1")
axes[0].plot(xi, xi / (p.Lc / 2), label=r"pitch: $\xi/(L_c/2)$")
axes[0].plot(xi, X / np.abs(X).max(), label=r"bending: $X(\xi)/\max|X|$")
axes[0].set_title("basis shapes")
for ax, n in zip(axes[1:], names):
    cases = (("without dampers", bare, "-"), ("with dampers", veh, "--"))
    for label, vehicle, ls in cases:
        freq = modal_analysis(vehicle)[n].frequency_hz
        ax.plot(xi, carbody_shape(vehicle, n), ls, label=f"{label} ({freq:.2f} Hz)")
    ax.set_title(f"carbody {n} mode")
for ax in axes:
    for x0 in (-p.ac, p.ac):
        ax.axvline(x0, color="k", ls=":", lw=0.8)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel(r"position along the carbody $\xi$ (m, front > 0)")
    ax.legend(fontsize=7, loc="lower center")
    ax.grid(alpha=0.3)
axes[0].set_ylabel("vertical displacement (normalised, -)")
axes[0].set_ylim(-1.3, 1.3)
fig.tight_layout()

# %% [markdown]
# **What to take away.** The vehicle is an ordinary `control.StateSpace` with named
# signals, so all of python-control's analysis applies. The anti-yaw dampers change the
# pitch and bending modes far more than bounce, and a Maxwell damper has an optimum $c$
# for each $k$. Notebook 02 turns this model into a ride-comfort number.
