"""Figures of Coleman 1998, ch. 3: Figs 3.4 and 3.5 (simulated states with the closed-form centres)
and a stability diagram the seed does not have (critical speed against the inertias, with
simulated outcomes on a grid)."""

from __future__ import annotations

import math

import numpy as np

from pdtk.studies import rolling_disk as st

LABELS = ("heading φ", "bank ψ", "pitch θ", "heading rate φ'", "bank rate ψ'", "pitch rate θ'")


def _states(model: str, p, speed: float, centres: dict[int, float], title: str):
    import matplotlib.pyplot as plt

    t = np.linspace(0.0, 5.0, 2001)
    xs = st.simulate(model, p, st.upright(speed, 1e-3), t)
    fig, axes = plt.subplots(4, 2, figsize=(9, 10), constrained_layout=True)
    for k, ax in enumerate(axes[:3].T.ravel()):
        ax.plot(t, xs[:, k], lw=1)
        if k in centres:
            ax.axhline(centres[k], color="C3", ls="--", lw=0.8, label="closed form (linear)")
            ax.legend(fontsize=7, loc="lower right")
        ax.set_ylabel(LABELS[k])
        ax.set_xlabel("τ")
    ground = axes[3, 0]
    ground.plot(xs[:, 6], xs[:, 7], lw=1)
    ground.set_xlabel("contact x / r")
    ground.set_ylabel("contact y / r")
    ground.set_title("path of the contact point", fontsize=9)
    energy = st.np_module(model).energy(xs, p)
    axes[3, 1].plot(t, energy - energy[0], lw=1)
    axes[3, 1].set_xlabel("τ")
    axes[3, 1].set_ylabel("E − E₀")
    fig.suptitle(title, fontsize=10)
    return fig


def fig_3_4(quick: bool = False):
    from pdtk.claims import rolling_disk as rc

    c = rc.cf()
    centres = {1: rc.closed(c.psi_star), 3: rc.closed(c.phi_dot_star)}
    return _states(
        "rolling_disk",
        st.pvec("rolling_disk"),
        rc.SPEED,
        centres,
        "Fig. 3.4: uniform disk, 2J = 0.5, Δψ₀ = 0.001, θ'₀² = 100 λ²/2 (generated C simulator)",
    )


def fig_3_5(quick: bool = False):
    from pdtk.claims import oblique_disk as oc

    c = oc.cf()
    centres = {1: oc.closed(c.psi_ss), 3: oc.closed(c.phi_dot_star)}
    return _states(
        "oblique_disk",
        oc.p_fig(),
        oc.SPEED,
        centres,
        "Fig. 3.5: disk with oblique masses, 2J = 0.5, A = B = 0.5, C = 0.25, Δψ₀ = 0.001, θ'₀ = 10",
    )


def stability_diagram(quick: bool = False):
    """Critical speed^2 against the inertias: the disk (3.12 generalised) and the oblique masses (3.23)."""
    import matplotlib.pyplot as plt
    import sympy as sp

    from pdtk.claims import oblique_disk as oc
    from pdtk.claims import rolling_disk as rc
    from pdtk.derivations import oblique_disk as od
    from pdtk.derivations import rolling_disk as rd

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    disk = sp.lambdify((rd.axial, rd.diametral), rc.cf().critical_speed2, "numpy")
    ia = np.linspace(0.05, 1.0, 200)
    for ratio in (0.5, 0.75, 1.0):
        left.plot(
            ia, disk(ia, ratio * ia), label=f"I_d = {ratio:g} I_a" + (" (thin disk: λ²/2)" if ratio == 0.5 else "")
        )
    n = 4 if quick else 8
    for ratio, marker in ((0.5, "o"), (1.0, "s")):
        for a in np.linspace(0.15, 1.0, n):
            crit = float(disk(a, ratio * a))
            for f in (0.8, 1.25):
                p = st.pvec("rolling_disk", axial=a, diametral=ratio * a)
                res = st.outcome("rolling_disk", p, math.sqrt(f * crit), t_end=60.0)
                left.plot(a, f * crit, marker, ms=4, mfc="none" if res == "grows" else "C2", mec="k", mew=0.5)
    left.set_xlabel("axial inertia I_a / (m r²)")
    left.set_ylabel("critical θ'₀² (τ units)")
    left.set_yscale("log")
    left.set_title("rolling disk: neutral above, unstable below\n(markers: simulated; hollow = grows)", fontsize=9)
    left.legend(fontsize=8)
    crit = sp.lambdify((od.J2, od.B), oc.cf().critical_speed2.subs({od.A: 0.5, od.C: 0.25}), "numpy")
    b = np.linspace(0.0, 1.5, 200)
    for j2 in (0.25, 0.5, 1.0):
        right.plot(b, crit(j2, b), label=f"2J = {j2:g}")
    for j2 in (0.5,):
        for bb in np.linspace(0.25, 1.5, n):
            c2 = float(crit(j2, bb))
            for f in (0.8, 1.25):
                p = st.pvec("oblique_disk", inertia=j2, A=0.5, B=float(bb), C=0.25)
                res = st.outcome("oblique_disk", p, math.sqrt(f * c2), t_end=60.0)
                right.plot(
                    bb, f * c2, "o", ms=4, mfc={"grows": "none", "decays": "C2"}.get(res, "C1"), mec="k", mew=0.5
                )
    right.set_xlabel("B = I_zz^G / (m_T r²)   (A = 0.5, C = 0.25)")
    right.set_ylabel("critical θ'₀² (eq. 3.23)")
    right.set_title("disk with oblique masses: asymptotically stable above (C > 0)\n(filled = decays)", fontsize=9)
    right.legend(fontsize=8)
    return fig
