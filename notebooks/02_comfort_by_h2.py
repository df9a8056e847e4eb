# %% [markdown]
# # 02 — Ride comfort as an H2 norm
#
# The comfort index of EN 12299 (vertical, Gaussian form used by the paper) is
# $N_{MV,z} = 6\,\Phi^{-1}(0.95)\,a_w$, where $a_w$ is the RMS of the carbody vertical
# acceleration weighted by the filter $W_{ab}$ that models human sensitivity. For a
# random track the variance $a_w^2$ is an integral over frequency — or, equivalently, the
# squared **H2 norm** of one linear system driven by unit white noise:
#
# $$w \xrightarrow{\ W(s)\ } (\eta, \dot\eta) \xrightarrow{\ e^{-s\tau_j}\ }
#   (z_{wj}, \dot z_{wj}) \xrightarrow{\ \text{vehicle}\ } a_p
#   \xrightarrow{\ W_{ab}(s)\ } a_{w,p}.$$
#
# This notebook builds that chain, computes the variance from a Lyapunov equation step by
# step, compares the toolkit's three methods, shows how the Padé delay approximation
# converges, and plots the weighting filter.

# %%
import time
import warnings

import control as ct
import matplotlib.pyplot as plt
import numpy as np
import scipy.linalg
from scipy.stats import norm

from ayd_ss import (
    ComfortModel,
    PadeSettings,
    Vehicle,
    acceleration_psd,
    comfort_chain,
    nmv,
    track_spectrum,
    wab,
)

veh = Vehicle.from_paper(k=1e7, c=5e5, alpha_deg=10.0)
speed_kmh = 300.0
V = speed_kmh / 3.6  # m/s

# %% [markdown]
# ## 1. The track as filtered white noise
#
# The ORE B176 spectrum of the vertical irregularity, seen at speed $V$, is
# $G(\omega) = A\Omega_c^2 V^3 / ((\omega^2 + V^2\Omega_c^2)(\omega^2 + V^2\Omega_r^2))$.
# It is exactly $|W(j\omega)|^2$ for the second-order shaping filter
# $W(s) = \sqrt{A\Omega_c^2V^3}/((s + V\Omega_c)(s + V\Omega_r))$ driven by unit white
# noise. The filter's second state also gives $\dot\eta$, which the primary dampers need.
# The smallest Lyapunov example: the variance of $\eta$ is $C P C^T$ with
# $AP + PA^T + BB^T = 0$, and must equal the closed form $(1/\pi)\int_0^\infty G\,d\omega$.

# %%
spec = track_spectrum("low")  # A = 1.080e-6 rad m, the paper's low-quality track
W = spec.shaping_filter(V)
print(W.input_labels, "->", W.output_labels)

f = np.logspace(-2, 2, 800)  # Hz
omega = 2 * np.pi * f
W_resp = ct.frequency_response(W["eta", "w"], omega)
fig, ax = plt.subplots(figsize=(7, 4))
ax.loglog(f, spec.temporal_psd(omega, V), lw=3, alpha=0.5,
          label=r"ORE B176 $G(\omega)$")
ax.loglog(f, np.abs(W_resp.complex) ** 2, "k--", lw=1, label=r"$|W(j\omega)|^2$")
ax.set_xlabel("frequency (Hz)")
ax.set_ylabel(r"track PSD $G$ (m$^2$/(rad/s))")
ax.set_title(f"track irregularity seen at {speed_kmh:g} km/h")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
fig.tight_layout()

A_t, B_t = np.asarray(W.A), np.asarray(W.B)
P_t = scipy.linalg.solve_continuous_lyapunov(A_t, -B_t @ B_t.T)
c_eta = np.asarray(W["eta", "w"].C)
print(f"var(eta): Lyapunov {(c_eta @ P_t @ c_eta.T).item():.6e} m^2,"
      f" closed form {spec.variance(V):.6e} m^2")

# %% [markdown]
# ## 2. The whole chain as one state-space system
#
# `comfort_chain` joins, by named signals, the shaping filter, the wheelset delays (Padé
# all-pass sections in state space), the vehicle, and one $W_{ab}$ filter per point. Its
# input is the white noise `w`; its outputs are the weighted accelerations `aw_*` and the
# unweighted ones `a_*`.

# %%
chain = comfort_chain(veh, speed_kmh)
print("input :", chain.input_labels)
print("outputs:", chain.output_labels)
print("states per block:", {s.name: s.nstates for s in chain.syslist},
      "total", chain.nstates)

# %% [markdown]
# The same chain seen in the frequency domain: the track PSD, shaped by the vehicle's
# response (the carbody modes and the geometric-filtering notches) and then by $W_{ab}$,
# gives the PSD of the weighted acceleration. Its area is the variance $a_w^2$.

# %%
f = np.linspace(0.05, 40.0, 8000)  # Hz
G_a = acceleration_psd(veh, speed_kmh, f)
G_aw = acceleration_psd(veh, speed_kmh, f, weighted=True)
fig, axes = plt.subplots(1, 2, figsize=(13, 4))
for ax, (G, what) in zip(axes, ((G_a, "unweighted"), (G_aw, "weighted by $W_{ab}$"))):
    for key, point in (("center", "C"), ("front", "B1"), ("rear", "B2")):
        ax.semilogy(f, G[key], lw=1, label=point)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(r"acceleration PSD ((m/s$^2$)$^2$/Hz)")
    ax.set_title(f"carbody acceleration, {what}, {speed_kmh:g} km/h")
    ax.set_ylim(1e-7, 1e-1)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
fig.tight_layout()
area = {key: np.trapezoid(G_aw[key], f) for key in G_aw}
print("area under the weighted PSD, 0.05-40 Hz (m^2/s^4):",
      {k: round(float(v), 5) for k, v in area.items()})

# %% [markdown]
# ## 3. The variance from the Lyapunov equation, step by step
#
# For $\dot x = Ax + Bw$, $y = Cx$ with unit white noise $w$ and $A$ stable, the state
# covariance $P$ solves $AP + PA^T + BB^T = 0$ and the output variances are the diagonal
# of $CPC^T$. The H2 norm needs $D = 0$ (white noise fed straight through has infinite
# variance).

# %%
A, B, C, D = (np.asarray(m, dtype=float)
              for m in (chain.A, chain.B, chain.C, chain.D))

# Step 1: the chain must be asymptotically stable, or no stationary variance exists.
re_max = np.linalg.eigvals(A).real.max()
print(f"step 1: max Re(eig A) = {re_max:.4f} 1/s (< 0: stable)")
# Step 2: strictly proper.
print(f"step 2: max |D| = {np.abs(D).max()}")
# Step 3: solve the Lyapunov equation (Bartels-Stewart) and symmetrise the round-off.
P = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
P = 0.5 * (P + P.T)
# Step 4: check the residual, relative to the size of the terms.
res = np.linalg.norm(A @ P + P @ A.T + B @ B.T)
scale = 2 * np.linalg.norm(A) * np.linalg.norm(P) + np.linalg.norm(B @ B.T)
print(f"step 4: relative residual {res / scale:.1e}")
# Step 5: the output variances.
var = np.einsum("ij,jk,ik->i", C, P, C)
aw = np.sqrt(var[:3])
z95 = norm.ppf(0.95)
print(f"step 5: a_w = {np.round(aw, 5)} m/s^2 at C, B1, B2")
print(f"        NMV_z = 6 Phi^-1(0.95) a_w = {np.round(6 * z95 * aw, 4)}")

by_pade = nmv(speed_kmh, method="pade")
by_exact = nmv(speed_kmh)
ours = dict(zip(["center", "front", "rear"], 6 * z95 * aw))
for key in ours:
    print(f"{key:6s}  by hand {ours[key]:.6f}  "
          f"nmv(method='pade') {getattr(by_pade, key):.6f}  "
          f"exact delays {getattr(by_exact, key):.6f}")
by_exact

# %% [markdown]
# ### Why not `control.norm(sys, 2)`?
#
# python-control 0.10 computes the same Gramian but, without the optional `slycot`
# package, returns `inf` as soon as any eigenvalue of $P$ comes out negative. $P$ is
# positive semi-definite in exact arithmetic, but this chain has weakly controllable
# states, so round-off leaves eigenvalues of order $-10^{-15}$: a stable system reported
# as having infinite variance. The toolkit therefore solves the Lyapunov equation itself,
# symmetrises, checks the residual, and checks stability and $D = 0$ explicitly.

# %%
eig_P = np.linalg.eigvalsh(P)
print(f"eigenvalues of P: min {eig_P.min():.1e}, max {eig_P.max():.2e}")
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    h2 = ct.norm(chain["aw_C", "w"], 2)
print(f"ct.norm(chain['aw_C', 'w'], 2)**2 = {h2**2}  "
      f"(Lyapunov by hand: {var[0]:.6f})")
for w in caught:
    print("python-control warned:", w.message)

# %% [markdown]
# ## 4. Three methods, one number
#
# `nmv(..., method=...)` offers three independent routes to the same variance:
#
# * `"exact"` (default): exact delays, through the closed form of the delayed
#   cross-correlations of the delay-free paths (pole–residue form); no approximation;
# * `"pade"`: the Lyapunov equation of the Padé chain above (delays approximated);
# * `"frequency"`: the paper's integral $(1/\pi)\int_0^\infty G(\omega)|H(j\omega)|^2
#   d\omega$ with exact $e^{-j\omega\tau}$, on a grid refined until it converges.
#
# They must agree; `"exact"` is also by far the fastest, which is what makes sweeps cheap.
# The Padé chain grows as the speed falls (longer delays need more sections).

# %%
model = ComfortModel(veh)
rows = []
for v_kmh in (80.0, 160.0, 300.0):
    ref = None
    for method in ("exact", "pade", "frequency"):
        t0 = time.perf_counter()
        r = model.nmv(v_kmh, method=method)
        dt = time.perf_counter() - t0
        vals = np.array([r.center, r.front, r.rear])
        ref = vals if ref is None else ref
        rows.append((v_kmh, method, *vals, np.max(np.abs(vals / ref - 1)), dt))
print(f"{'km/h':>5} {'method':>10} {'NMV C':>9} {'NMV B1':>9} {'NMV B2':>9}"
      f" {'max rel. diff':>14} {'time (s)':>9}")
for v_kmh, method, c, b1, b2, d, dt in rows:
    print(f"{v_kmh:5.0f} {method:>10} {c:9.5f} {b1:9.5f} {b2:9.5f} {d:14.1e} {dt:9.4f}")

# %% [markdown]
# ## 5. Padé order convergence
#
# A delay $e^{-s\tau}$ is approximated by $m$ cascaded Padé sections of order $n$, each
# for $\tau/m$. The approximation is good where $\omega\tau/m \lesssim n$: its phase
# error grows like $(\omega\tau/m)^{2n+1}$. At low speed the delays are long, so for a
# fixed number of sections the order needed rises as $V$ falls. Below, with $m = 2$
# sections per link of the wheelset chain, the relative error of the weighted variance
# (worst of C, B1, B2) against the exact-delay value, and the size of the chain. The
# floor near $10^{-8}$–$10^{-6}$ is round-off (Padé pole accuracy and the Lyapunov solve),
# not truncation.

# %%
orders = np.arange(1, 17)
speeds_kmh = [100.0, 200.0, 300.0]
sections = 2
err = {}
for v_kmh in speeds_kmh:
    exact = model.variances(v_kmh / 3.6)[0]
    err[v_kmh] = [np.max(np.abs(model.variances(
        v_kmh / 3.6, method="pade",
        pade=PadeSettings(order=int(n), sections=sections))[0] / exact - 1))
        for n in orders]
nstates = [comfort_chain(veh, 300.0,
                         pade=PadeSettings(order=int(n), sections=sections)).nstates
           for n in orders]

fig, axes = plt.subplots(1, 2, figsize=(13, 4.2))
for v_kmh in speeds_kmh:
    axes[0].semilogy(orders, err[v_kmh], "o-", ms=4, label=f"{v_kmh:g} km/h")
axes[0].set_xlabel("Padé order n per section (-)")
axes[0].set_ylabel("relative error of the weighted variance (-)")
axes[0].set_title(f"Padé chain vs exact delays, {sections} sections per link")
axes[0].grid(True, which="both", alpha=0.3)
axes[0].legend()
axes[1].plot(orders, nstates, "s-", ms=4)
axes[1].set_xlabel("Padé order n per section (-)")
axes[1].set_ylabel("states in the comfort chain (-)")
axes[1].set_title("size of the chain (3 links x 2 sections x n, + 44)")
axes[1].grid(alpha=0.3)
fig.tight_layout()

# %% [markdown]
# The default `PadeSettings()` (order 6) chooses the number of sections from the speed
# so that each wheelset's phase error stays below 0.01 rad up to 30 Hz; the cost is in
# states:

# %%
for v_kmh in (50.0, 100.0, 200.0, 300.0):
    n_auto = comfort_chain(veh, v_kmh).nstates
    e_auto = np.max(np.abs(model.variances(v_kmh / 3.6, method="pade")[0]
                           / model.variances(v_kmh / 3.6)[0] - 1))
    print(f"{v_kmh:5.0f} km/h: {n_auto:4d} states, relative error {e_auto:.1e}")

# %% [markdown]
# ## 6. The comfort weighting $W_{ab}$
#
# $W_{ab} = W_a W_b$: $W_a$ band-limits to 0.4–100 Hz; $W_b$ follows the human body's
# sensitivity to vertical vibration, with $|W_{ab}| \approx 1$ from about 4 to 16 Hz and
# about 0.4 near 1 Hz. This is why the
# carbody's 8 Hz bending mode matters so much for comfort although its displacement is
# small, while the 1.2 Hz bounce is weighted down. The toolkit realises $W_{ab}$ as a
# cascade of second-order sections (8 states); the EN 12299 set is the default, the
# ISO 8041 set is available as `wab("iso8041")`.

# %%
f = np.logspace(-2, 3, 1000)  # Hz
fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
for standard, ls in (("en12299", "-"), ("iso8041", "--")):
    resp = ct.frequency_response(wab(standard), 2 * np.pi * f)
    axes[0].loglog(f, np.abs(resp.complex), ls, label=f"$W_{{ab}}$ {standard}")
    phase = np.degrees(np.unwrap(np.angle(resp.complex)))
    axes[1].semilogx(f, phase, ls, label=standard)
for fm in (1.2, 8.0):
    for ax in axes:
        ax.axvline(fm, color="0.6", lw=0.8, ls=":")
axes[0].text(1.25, 1.2e-3, "bounce", fontsize=8)
axes[0].text(8.3, 1.2e-3, "bending", fontsize=8)
axes[0].set_ylabel(r"$|W_{ab}|$ (-)")
axes[0].set_ylim(1e-3, 2)
axes[1].set_ylabel("phase (deg)")
axes[1].set_xlabel("frequency (Hz)")
axes[0].set_title("EN 12299 comfort weighting (Bode plot)")
for ax in axes:
    ax.grid(True, which="both", alpha=0.3)
axes[0].legend()
fig.tight_layout()

# %% [markdown]
# **What to take away.** Ride comfort is one H2 norm of one state-space chain. The toolkit
# computes it with exact delays by default, checks it against two independent routes,
# and never trusts a silent `inf` or a companion-form filter.
