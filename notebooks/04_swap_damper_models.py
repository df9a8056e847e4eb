# %% [markdown]
# # 04 — Swapping the anti-yaw damper model
#
# The paper models each anti-yaw damper as a Maxwell element. Real dampers also have
# rubber end-bushings, valve and oil compliance, and sometimes a parallel stiffness; a
# designer may want to try a model of their own. In `ayd_ss` any **constitutive law**
# can be the anti-yaw damper, as long as it is a continuous-time `control.StateSpace`
# with
#
# * inputs `("delta", "delta_dot")`: the damper's elongation (m) and its rate (m/s),
# * output `("F",)`: the axial force (N, tension positive),
# * a stable $A$ (any number of internal states).
#
# Its **dynamic stiffness** $Z(j\omega) = F/\delta$ (storage part $\mathrm{Re}\,Z$, loss
# part $\mathrm{Im}\,Z$) is what the vehicle feels. This notebook defines two models,
# plugs each in, and compares their dynamic stiffness and their effect on the carbody
# modes, on comfort ($N_{MV}$) and on the acceleration spectra.

# %%

import control as ct
import matplotlib.pyplot as plt
import numpy as np

from ayd_ss import (
    ComfortModel,
    Maxwell,
    MaxwellBushing,
    Vehicle,
    acceleration_psd,
    evaluate,
    is_passive,
    modal_analysis,
)
from ayd_ss.comfort.model import Z95
from ayd_ss.dampers import law_dynamic_stiffness

# %% [markdown]
# ## 1. A library model: Maxwell damper with bushings
#
# `MaxwellBushing(k, c, k_s, k_p)`: the Maxwell damper ($k$, $c$) in series with the
# end-bushing stiffness $k_s$, all in parallel with a bushing path $k_p$:
# $Z(s) = k_p + 1/(1/k_s + 1/k + 1/(cs))$. The parallel path gives the damper a static
# stiffness $k_p$; the series bushing softens it at high frequency.

# %%
paper = Maxwell(k=1e7, c=5e5)
bushed = MaxwellBushing(k=1e7, c=5e5, k_s=4e7, k_p=5e5)
bushed

# %%
law = bushed.statespace()
print(law.input_labels, "->", law.output_labels, "states", law.state_labels)
w = 2 * np.pi * np.logspace(-2, 2, 200)
ratio = law_dynamic_stiffness(bushed, w) / bushed.dynamic_stiffness(w)
gap = np.max(np.abs(ratio - 1))
print(f"state space vs closed-form Z: max relative difference {gap:.1e}")
print("passive:", is_passive(bushed))

# %% [markdown]
# ## 2. A model of your own, as a raw `control.StateSpace`
#
# Say the rig shows that the end-bushings are lossy: each behaves as a Kelvin–Voigt
# element ($k_b$, $c_b$) in series with the Maxwell damper,
#
# $$\frac{1}{Z(s)} = \frac{1}{k_b + c_b s} + \frac{1}{k} + \frac{1}{cs}.$$
#
# Take as states the dashpot elongation $e_c$ and the bushing elongation $e_b$. The spring
# $k$ carries the rest, $\delta - e_c - e_b$, and all three elements carry the same force
# $F = k(\delta - e_c - e_b)$, so $c\,\dot e_c = F$ and $c_b\,\dot e_b = F - k_b e_b$:

# %%
k, c, k_b, c_b = 1e7, 5e5, 4e7, 4e4  # N/m, N s/m, N/m, N s/m
A = [[-k / c, -k / c],
     [-k / c_b, -(k + k_b) / c_b]]
B = [[k / c, 0.0],
     [k / c_b, 0.0]]
C = [[-k, -k]]
D = [[k, 0.0]]
lossy = ct.ss(A, B, C, D, inputs=["delta", "delta_dot"], outputs=["F"],
              states=["e_c", "e_b"], name="lossy_bushing_damper")


def z_lossy(omega):
    s = 1j * np.asarray(omega)
    return 1.0 / (1.0 / (k_b + c_b * s) + 1.0 / k + 1.0 / (c * s))


gap = np.max(np.abs(law_dynamic_stiffness(lossy, w) / z_lossy(w) - 1))
print(f"state space vs the formula above: max relative difference {gap:.1e}")
print("passive:", is_passive(lossy))

# %% [markdown]
# The vehicle checks the signal convention, stability and passivity when it is built. A
# law with other signal names is refused with a one-line message:

# %%
wrong = ct.ss(A, B, C, D, inputs=["x", "v"], outputs=["F"])
try:
    Vehicle(damper=wrong)
except ValueError as err:
    print("ValueError:", err)

# %% [markdown]
# ## 3. Plug each in as the anti-yaw damper

# %%
alpha_deg = 10.0
vehicles = {
    "no anti-yaw dampers": Vehicle(damper=None, alpha_deg=alpha_deg),
    "Maxwell (paper)": Vehicle(damper=paper, alpha_deg=alpha_deg),
    "Maxwell + bushings": Vehicle(damper=bushed, alpha_deg=alpha_deg),
    "lossy bushings (own StateSpace)": Vehicle(damper=lossy, alpha_deg=alpha_deg),
}
vehicles["lossy bushings (own StateSpace)"]

# %% [markdown]
# ## 4. Dynamic stiffness
#
# Magnitude and loss angle $\arg Z$ of one damper. A Maxwell damper is a dashpot at low
# frequency (loss angle 90°) and a spring $k$ above its corner $k/(2\pi c) \approx 3$ Hz.
# The parallel bushing adds a floor $k_p$ at low frequency; the series bushings lower the
# high-frequency stiffness to $k k_s/(k + k_s)$ — and, when lossy, keep some loss there.
# The band that matters for the carbody is roughly 1–10 Hz (bounce to bending).

# %%
f = np.logspace(-2, 2, 600)  # Hz
laws = {"Maxwell (paper)": paper, "Maxwell + bushings": bushed,
        "lossy bushings (own StateSpace)": lossy}
fig, axes = plt.subplots(1, 2, figsize=(13, 4.2))
for label, law in laws.items():
    Z = law_dynamic_stiffness(law, 2 * np.pi * f)
    axes[0].loglog(f, np.abs(Z), label=label)
    axes[1].semilogx(f, np.degrees(np.angle(Z)), label=label)
axes[0].set_ylabel("|Z| (N/m)")
axes[1].set_ylabel("loss angle arg Z (deg)")
for ax in axes:
    ax.axvspan(1.0, 10.0, color="0.92", zorder=0)
    ax.set_xlabel("frequency (Hz)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
axes[0].set_title("dynamic stiffness of one damper (grey: carbody modes)")
fig.tight_layout()

# %% [markdown]
# ## 5. Carbody modes
#
# The dampers act on the carbody's slope through their height $h$ below the neutral
# fibre, so pitch and bending respond most.

# %%
modes = ("bounce", "pitch", "bending")
print(f"{'damper':34s}" + "".join(f"{m:>18s}" for m in modes))
for label, veh in vehicles.items():
    res = modal_analysis(veh)
    cells = "".join(f"{res[m].frequency_hz:8.2f} Hz {res[m].damping_ratio:6.3f}"
                    for m in ("bounce", "pitch", "bending"))
    print(f"{label:34s}{cells}")
print("(damped frequency, damping ratio)")

# %% [markdown]
# ## 6. Comfort against speed
#
# $N_{MV,z} = 6\,\Phi^{-1}(0.95)\,a_w$ at the three points, exact delays, low-quality
# track. One `ComfortModel` per vehicle is factorised once and evaluated at every speed.

# %%
speeds = np.arange(20.0, 352.0, 4.0)  # km/h
nmv_curves = {}
for label, veh in vehicles.items():
    var_w, _ = ComfortModel(veh).variances_batch(speeds / 3.6)
    nmv_curves[label] = 6 * Z95 * np.sqrt(var_w)

fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), sharey=True)
for i, point in enumerate(["C", "B1", "B2"]):
    for label, curve in nmv_curves.items():
        axes[i].plot(speeds, curve[:, i], label=label,
                     ls="--" if label.startswith("no ") else "-")
    axes[i].set_title(f"point {point}")
    axes[i].set_xlabel("speed (km/h)")
    axes[i].grid(alpha=0.3)
axes[0].set_ylabel(r"comfort index $N_{MV,z}$ (-)")
axes[0].legend(fontsize=8)
fig.tight_layout()

# %%
for label, veh in vehicles.items():
    r = evaluate(veh, 300.0)
    print(f"{label:34s} NMV at 300 km/h: "
          f"C {r.center:.3f}  B1 {r.front:.3f}  B2 {r.rear:.3f}")
evaluate(vehicles["lossy bushings (own StateSpace)"], 300.0)

# %% [markdown]
# ## 7. Acceleration spectra at 300 km/h
#
# Where the difference comes from: the PSD of the carbody vertical acceleration (one
# sided, exact delays). The bending peak near 8 Hz is what the dampers act on.

# %%
f = np.linspace(0.1, 20.0, 2000)  # Hz
fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), sharey=True)
for label, veh in vehicles.items():
    G = acceleration_psd(veh, 300.0, f)
    for ax, key in zip(axes, ("center", "front", "rear")):
        ls = "--" if label.startswith("no ") else "-"
        ax.semilogy(f, G[key], lw=1, label=label, ls=ls)
for ax, point in zip(axes, ("C", "B1", "B2")):
    ax.set_title(f"point {point}, 300 km/h")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylim(1e-6, 5e-1)
    ax.grid(True, which="both", alpha=0.3)
axes[0].set_ylabel(r"acceleration PSD ((m/s$^2$)$^2$/Hz)")
axes[0].legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# **What to take away.** A damper model is just a StateSpace with the right signal
# names; the vehicle, the modal analysis, the comfort methods and the sweeps take it
# unchanged. To reuse a model, or to have it fitted to rig data, see
# `ayd_ss.dampers.DamperModel` and `ayd_ss.dampers.fit_damper`.
