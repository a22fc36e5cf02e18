"""Coleman 1998, chapter 5 figures, and the simplest walker's bifurcation diagram and basin.

Lines come from continuation on the generated C simulator; markers are independent scipy gaits
(variational multipliers), so each figure is also a cross-check of the two paths.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from scipy.integrate import solve_ivp

from pdtk.derivations import walker_2d as w
from pdtk.studies import walker_2d as st

LINE, DOT = {"color": "C0", "lw": 1.4}, {"color": "C3", "ms": 4, "ls": "none", "marker": "o"}


def _orbit(model: str, params: dict, s0, n: int = 400):
    """One step of the gait near ``s0``: times and states (scipy dense output from the gait)."""
    rep = st.gait(model, params, s0)
    system = st.scipy_system(model)
    p = st.vector(model, params)
    sol = solve_ivp(
        lambda t, x: system.rhs(x, p), (0.0, rep.period), rep.state, rtol=1e-10, atol=1e-12, dense_output=True
    )
    t = np.linspace(0.0, rep.period, n)
    return rep, t, sol.sol(t)


def _gait_panel(fig, spec, model, params, s0, title):
    rep, t, x = _orbit(model, params, s0)
    ax1, ax2 = fig.add_subplot(spec[0]), fig.add_subplot(spec[1])
    ax1.plot(t, x[0], color="k", lw=2.2, label="stance leg theta_st")
    ax1.plot(t, x[0] + x[1] - math.pi, color="k", lw=0.9, label="swing leg theta_sw + theta_st - pi")
    ax1.axhline(0, color="0.85", lw=0.6)
    ax1.set_xlabel("tau")
    ax1.set_ylabel("angle from the slope normal (rad)")
    mults = rep.fixed_point.multipliers
    ax1.set_title(f"{title}\ntau* = {rep.period:.5f}, |sigma|max = {np.max(np.abs(mults)):.4f}", fontsize=9)
    ax1.legend(fontsize=7)
    ax2.plot(x[0], x[2], color="k", lw=2.2, label="stance")
    ax2.plot(x[0] + x[1] - math.pi, x[2] + x[3], color="k", lw=0.9, label="swing (absolute)")
    ax2.set_xlabel("angle (rad)")
    ax2.set_ylabel("rate")
    ax2.set_title("phase portrait", fontsize=9)
    ax2.legend(fontsize=7)


def fig_5_5(quick: bool = False):
    fig = plt.figure(figsize=(11, 4.2))
    spec = fig.add_gridspec(1, 2)
    _gait_panel(
        fig,
        spec,
        "walker_2d",
        dict(st.FIG_5_5, slope=st.PI_350),
        st.SEED_GAIT,
        "Fig. 5.5: I = 0.0827, x = 0, z = 0.878, slope pi/350",
    )
    return fig


def fig_5_11(quick: bool = False):
    fig = plt.figure(figsize=(11, 8))
    spec = fig.add_gridspec(2, 2)
    _gait_panel(
        fig,
        [spec[0, 0], spec[0, 1]],
        "walker_2d",
        st.FIG_5_11,
        w.GAIT_FIG_5_11_DOUBLE,
        "Fig. 5.11: double-swing gait (I = 0.0001922, z = 0.998)",
    )
    _gait_panel(
        fig,
        [spec[1, 0], spec[1, 1]],
        "walker_2d",
        st.FIG_5_11,
        w.GAIT_FIG_5_11_SINGLE,
        "single-swing gait, same parameters",
    )
    fig.tight_layout()
    return fig


def fig_5_13(quick: bool = False):
    fig = plt.figure(figsize=(11, 4.2))
    spec = fig.add_gridspec(1, 2)
    _gait_panel(
        fig,
        spec,
        "simplest_walker",
        {"slope": 0.009},
        (-0.2003, 0.1998, -0.0158),
        "Fig. 5.13: the simplest walker, slope 0.009 (long-period gait)",
    )
    return fig


STUDIES = {
    "inertia": ("I", 0.05, 0.12, "Fig. 5.6"),
    "z": ("z", 0.4, 0.98, "Fig. 5.7"),
    "x": ("x", -0.003, 0.0015, "Fig. 5.8"),
    "slope": ("alpha", 0.001, 0.03, "Fig. 5.10"),
}


def _study(param: str, quick: bool):
    label, lo, hi, title = STUDIES[param]
    br = st.parameter_study(param, lo, hi)
    lam = br.lams()
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    rows = (
        ("|sigma|max", [p.spectral_radius for p in br.points], lambda r: r.fixed_point.spectral_radius),
        ("tau*", [p.period for p in br.points], lambda r: r.period),
        ("theta_st*", [p.s[0] for p in br.points], lambda r: r.section[0]),
    )
    checks = np.linspace(lam.min(), lam.max(), 4 if quick else 7)[1:-1]
    for ax, (name, values, of_report) in zip(axes, rows):
        ax.plot(lam, values, label="continuation (generated C)", **LINE)
        for v in checks:
            near = min(br.points, key=lambda p, v=v: abs(p.lam - v))
            try:
                rep = st.gait("walker_2d", dict(st.BASE, **{param: float(near.lam)}), tuple(near.s))
            except FloatingPointError:
                continue
            ax.plot(near.lam, of_report(rep), **DOT)
        for b in br.bifurcations:
            ax.axvline(b.lam, color="0.6", ls=":", lw=0.8)
        ax.axvline(st.BASE[param], color="C2", lw=0.6, ls="--")
        ax.set_xlabel(label)
        ax.set_title(name, fontsize=9)
    axes[0].axhline(1.0, color="0.7", lw=0.6)
    axes[0].set_yscale("log")
    axes[0].plot([], [], label="scipy gaits (variational)", **DOT)
    axes[0].legend(fontsize=7)
    others = ", ".join(f"{k} = {v:.6g}" for k, v in st.BASE.items() if k != param)
    fig.suptitle(f"{title}: the gait family against {label} ({others}); dotted: bifurcations", fontsize=10)
    fig.tight_layout()
    return fig


def fig_5_6(quick: bool = False):
    return _study("inertia", quick)


def fig_5_7(quick: bool = False):
    return _study("z", quick)


def fig_5_8(quick: bool = False):
    return _study("x", quick)


def fig_5_10(quick: bool = False):
    return _study("slope", quick)


def fig_5_9(quick: bool = False):
    """Root locus of the three multipliers for -0.001 < x < the fold (x = 0.000981)."""
    br = st.parameter_study("x", -0.001, 0.0015)
    fold = st.fold_in_x()
    pts = [p for p in br.points if p.lam >= -0.001]
    pts = pts[: int(np.argmax([p.lam for p in pts])) + 1]  # up to the fold, not back along the other side
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    m = np.array([p.multipliers for p in pts])
    for j in range(m.shape[1]):
        ax.plot(m[:, j].real, m[:, j].imag, ".", ms=3, color=f"C{j}")
    ax.plot(m[0].real, m[0].imag, "k>", ms=7, label="x = -0.001")
    ax.plot(fold.multipliers.real, fold.multipliers.imag, "ks", ms=6, mfc="none", label=f"fold x = {fold.lam:.6f}")
    th = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(th), np.sin(th), color="0.7", lw=0.7)
    ax.set_aspect("equal")
    ax.set_xlabel("Re sigma")
    ax.set_ylabel("Im sigma")
    ax.legend(fontsize=8)
    ax.set_title("Fig. 5.9: root locus against x (slope pi/350, I = 0.0827, z = 0.878)", fontsize=9)
    return fig


def bifurcation(quick: bool = False):
    """theta_st* on the attractor against the slope: period doubling into chaos, and the fall."""
    slopes = np.linspace(0.012, 0.0192, 120 if quick else 600)
    theta = st.bifurcation_diagram(slopes, transient=100 if quick else 400, keep=32 if quick else 64)
    fig, ax = plt.subplots(figsize=(9, 5))
    ax.plot(np.repeat(slopes, theta.shape[1]), theta.ravel(), ",k", alpha=0.6)
    for name, color in (("long", "C0"), ("short", "C1")):
        br = st.simplest_branch(name)
        pts = [p for p in br.points if 0.012 <= p.lam <= 0.0192]
        lam = np.array([p.lam for p in pts])
        th = np.array([p.s[0] for p in pts])
        stable = np.array([p.stable for p in pts])
        ax.plot(lam, th, color=color, lw=1.0, ls="--", label=f"{name}-period gait (period one; dashed: unstable)")
        ax.plot(lam, np.where(stable, th, np.nan), color=color, lw=2.0)
    for b in st.cascade():
        ax.axvline(b.lam, color="0.6", ls=":", lw=0.8)
    lost = sum(st.attractor_lost()) / 2
    ax.axvline(lost, color="C3", lw=0.8, label=f"walking ceases, slope {lost:.6f}")
    ax.set_xlabel("slope gamma (rad)")
    ax.set_ylabel("theta_st just after heelstrike")
    ax.set_title(
        "The simplest walker: period doublings at " + ", ".join(f"{b.lam:.6f}" for b in st.cascade()), fontsize=9
    )
    ax.legend(fontsize=7, loc="lower left")
    return fig


BASIN_SLOPE = 0.009
BASIN_WINDOW = ((-0.32, -0.08), (0.08, 0.36))  # (theta, theta') just after heelstrike


def basin(quick: bool = False):
    """Where the simplest walker ends up from (theta, theta') just after heelstrike (slope 0.009)."""
    n = 60 if quick else 200
    thetas = np.linspace(*BASIN_WINDOW[0], n)
    rates = np.linspace(*BASIN_WINDOW[1], n)
    codes = st.basin_grid(BASIN_SLOPE, thetas, rates)
    fig, ax = plt.subplots(figsize=(6.4, 5.4))
    cmap = plt.matplotlib.colors.ListedColormap(["0.92", "C0", "C1"])
    ax.pcolormesh(thetas, rates, codes.T, cmap=cmap, vmin=-0.5, vmax=2.5, shading="nearest")
    g = st.long_gait(BASIN_SLOPE)
    ax.plot(g[0], g[1], "w*", ms=10, mec="k", label="long-period gait")
    counts = {
        k: int(np.sum(codes == v)) for k, v in (("walks", st.WALKS), ("falls", st.FALLS), ("undecided", st.UNDECIDED))
    }
    ax.set_title(f"basin of the simplest walker, slope {BASIN_SLOPE}, 30 strides\n{counts}", fontsize=9)
    ax.set_xlabel("theta_st just after heelstrike")
    ax.set_ylabel("theta_st' just after heelstrike")
    ax.legend(fontsize=8)
    return fig
