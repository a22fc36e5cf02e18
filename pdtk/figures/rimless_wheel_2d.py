"""Coleman 1998, chapter 2 figures: closed forms as lines, independent numerics as markers."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import mpmath
import numpy as np
import sympy as sp

from pdtk.derivations import rimless_wheel_2d as rw
from pdtk.studies import rimless_wheel_2d as st

PI = math.pi
LINE, DOT = {"color": "C0", "lw": 1.4}, {"color": "C3", "ms": 4, "ls": "none", "marker": "o"}


def _closed():
    return rw.closed_forms()


def _numeric(expr, prm, *symbols):
    """A numpy function of ``symbols`` for ``expr`` at the other parameters ``prm``."""
    values = {k: v for k, v in _closed().subs(prm).items() if k not in symbols}
    f = sp.lambdify(symbols, expr.subs(values), "numpy")
    return lambda *args: np.broadcast_to(f(*args), np.broadcast(*args).shape) * 1.0


def _ev(expr, prm, **kw) -> float:
    return float(_closed().evaluate(expr, prm, **kw))


def fig_2_10(quick: bool = False):
    """P(z) at three slopes; the third panel shows the reversal branch the seed omits (FLAG-1)."""
    from pdtk.generated.rimless_wheel_2d import rimless_wheel_2d_np as gen

    cf = _closed()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, a, label in zip(axes, (PI / 15, PI / 6, PI / 4), ("pi/15 < pi/n", "pi/6 = pi/n", "pi/4 > pi/n")):
        prm = st.params(6, a)
        zs = np.linspace(-2.0, 2.0, 400 if not quick else 80)
        with np.errstate(invalid="ignore"):
            pz = _numeric(cf.return_map, prm, rw.z)(zs)
        pz = np.where(np.isfinite(pz), pz, np.nan)
        jumps = np.abs(np.diff(pz)) > 0.05
        pz[1:][jumps] = np.nan  # do not join the branches across a discontinuity
        ax.plot(zs, pz, label="closed form (eq. 2.25, corrected)", **LINE)
        zsim = np.linspace(-1.95, 1.95, 27 if not quick else 9)
        znext, _, _, status = gen.section_map(zsim[:, None], gen.params_array(n=6, slope=a))
        ok = status == 0
        ax.plot(zsim[ok], znext[ok, 0], label="generated numpy map", **DOT)
        ax.plot(zs, zs, color="0.6", lw=0.8, ls="--", label="identity")
        ax.axhline(0, color="0.85", lw=0.6)
        ax.axvline(0, color="0.85", lw=0.6)
        ax.set_title(f"alpha = {label}")
        ax.set_xlabel("z (after collision i)")
    axes[0].set_ylabel("P(z) (after collision i + 1)")
    axes[0].legend(fontsize=7, loc="upper left")
    fig.suptitle("Fig. 2.10: return map of the rimless wheel, 2J = 0.5, n = 6")
    return fig


def fig_2_14(quick: bool = False):
    cf = _closed()
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    prm0 = st.params(6, 0.2)
    a_c = float(cf.alpha_c(prm0, 15))
    alphas = np.linspace(a_c, PI / 2 * 0.999, 300)
    zf = _numeric(cf.z_lc, prm0, rw.alpha)
    ax.plot(alphas, zf(alphas), label="lc z* (eq. 2.26)", **LINE)
    ax.plot([0, PI / 6], [0, 0], color="C1", lw=2.0, label="stp z* = 0 (alpha < pi/n)")
    for a in np.linspace(a_c * 1.05, 1.5, 12 if not quick else 4):
        r = st.fixed_point(st.params(6, a), float(zf(a)) * 1.2)
        ax.plot(a, r.section[0], **DOT, label="Newton on the simulated map" if a == a_c * 1.05 else None)
    ax.axvline(a_c, color="0.5", ls=":", lw=0.8)
    ax.axvline(PI / 6, color="0.5", ls="--", lw=0.8)
    ax.text(a_c, ax.get_ylim()[1] * 0.9, " alpha_c", fontsize=8)
    ax.text(PI / 6, ax.get_ylim()[1] * 0.8, " pi/n", fontsize=8)
    ax.set_xlabel("slope alpha (rad)")
    ax.set_ylabel("fixed point z*")
    ax.legend(fontsize=8)
    ax.set_title("Fig. 2.14: fixed points against slope, 2J = 0.5, n = 6")
    return fig


def fig_2_16(quick: bool = False):
    cf = _closed()
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ns = list(range(3, 21 if not quick else 9))
    ax.plot(ns, [PI / n for n in ns], color="0.4", ls="--", label="pi/n")
    for k, j2 in enumerate((0.0, 1 / 3, 0.5, 1.0)):
        pts = []
        for n in ns:
            prm = st.params(n, 0.1, j2)
            if float(cf.evaluate(cf.mu, prm)) <= 0:
                continue  # mu <= 0: the wheel stops at every collision (Sec. 2.6.3)
            with mpmath.workdps(20):
                pts.append((n, float(cf.alpha_c(prm, 15))))
        xs, ys = zip(*pts)
        ax.plot(xs, ys, color=f"C{k}", marker=".", label=f"2J = {j2:.3g}")
        for n in xs[1:6:2] if not quick else xs[1:2]:
            ax.plot(n, st.alpha_c(n, j2), color=f"C{k}", marker="o", mfc="none", ms=8, ls="none")
    ax.plot([], [], color="k", marker="o", mfc="none", ls="none", label="simulated (P(dn z+) = dn z)")
    ax.set_yscale("log")
    ax.set_xlabel("number of spokes n")
    ax.set_ylabel("critical slope alpha_c (rad)")
    ax.legend(fontsize=8)
    ax.set_title("Fig. 2.16: critical slope (root of eq. 2.29 in (0, pi/n])")
    return fig


def fig_2_17(quick: bool = False, n_alpha: int | None = None, n_z: int | None = None, workers: int | None = None):
    """Basins from iterating the generated numpy map on a grid; closed-form boundaries overlaid."""
    cf = _closed()
    n, j2 = 6, 0.5
    n_alpha = n_alpha or (40 if quick else 300)
    n_z = n_z or (40 if quick else 300)
    alphas = np.linspace(0.0, 0.75, n_alpha)
    zs = np.linspace(-4.0, 2.0, n_z)
    codes = st.basin_grid(n, j2, alphas, zs, workers=workers)
    fig, ax = plt.subplots(figsize=(7, 5))
    cmap = plt.matplotlib.colors.ListedColormap(["white", "0.35", "0.8"])
    ax.pcolormesh(alphas, zs, codes.T, cmap=cmap, vmin=-1.5, vmax=1.5, shading="nearest", rasterized=True)
    prm = st.params(n, 0.1, j2)
    a_c = float(cf.alpha_c(prm, 15))
    shallow = np.linspace(0.0, PI / n, 200)
    inter = np.linspace(a_c, PI / n, 200)
    for expr, grid, style in ((cf.dn_z, shallow, "-"), (cf.up_z, shallow, "-"), (cf.up_zbar, inter, "--")):
        ax.plot(grid, _numeric(expr, prm, rw.alpha)(grid), color="C0", ls=style, lw=0.8)
    for m in (1, 2, 3):
        for expr in (cf.up_z_m, cf.up_zbar_m):
            f = _numeric(expr.subs(cf.m, m), prm, rw.alpha)
            ax.plot(inter, f(inter), color="C0", ls=":", lw=0.8)
    ax.axvline(a_c, color="C3", lw=0.8, ls=":")
    ax.axvline(PI / n, color="C3", lw=0.8, ls="--")
    ax.set_ylim(zs[0], zs[-1])
    ax.set_xlabel("slope alpha (rad)")
    ax.set_ylabel("z0 (after a collision)")
    ax.set_title(
        "Fig. 2.17: dark = goes to the stop, light = goes to the limit cycle\n"
        "(iterated generated map; lines: closed-form sequences of App. C)",
        fontsize=9,
    )
    return fig


def fig_2_26(quick: bool = False):
    cf = _closed()
    prm = st.params(6, PI / 15)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    zs = np.linspace(0, 0.5, 100)
    slope = _ev(cf.dKE / sp.Abs(rw.z), prm, z=0.5)
    dpe = _ev(cf.dPE, prm)
    ax.plot(zs, slope * zs, label=f"KE lost per collision, slope {slope:.4f} (eq. 2.49)", **LINE)
    ax.axhline(dpe, color="C1", label=f"PE gained per step = {dpe:.4f} (eq. 2.50)")
    for z0 in np.linspace(0.1, 0.5, 9 if not quick else 3):
        lost, gained, z_plus = st.collision_energy(prm, z0)
        ax.plot(z_plus, lost, **DOT, label="simulated collision" if z0 == 0.1 else None)
    ax.axvline(_ev(cf.z_lc, prm), color="0.3", ls="--", lw=0.8, label="lc z*")
    ax.axvline(_ev(cf.dn_z, prm), color="0.3", ls=":", lw=0.8, label="dn z")
    ax.set_xlabel("z (after collision)")
    ax.set_ylabel("energy (m g l)")
    ax.legend(fontsize=8)
    ax.set_title("Fig. 2.26: energy balance, alpha = pi/15, 2J = 0.5, n = 6")
    return fig


def fig_2_31(quick: bool = False):
    cf = _closed()
    a = PI / 7
    ns = list(range(4, 26 if not quick else 9))
    v, vd = [], []
    for n in ns:
        lc = cf.limit_cycle(st.params(n, a), 15)
        v.append(float(lc["v_avg"]))
        vd.append(float(lc["vdot_avg"]))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    a1.plot(ns, v, marker=".", **LINE)
    a2.plot(ns, vd, marker=".", **LINE, label="eq. 2.64 (closed form, quadrature)")
    for n in ns[:: 4 if not quick else 3]:
        prm = st.params(n, a)
        kin = st.limit_cycle_kinematics(prm, float(st.fixed_point(prm, _ev(cf.z_lc, prm) * 1.2).section[0]))
        a1.plot(n, kin["v_avg"], **DOT)
        a2.plot(n, kin["vdot_avg"], **DOT, label="simulated cycle" if n == ns[0] else None)
    a2.axhline(2 / 3 * math.sin(a), color="0.4", ls="--", label="lambda^2 sin(alpha) = 0.2893")
    a1.set_xlabel("n")
    a2.set_xlabel("n")
    a1.set_ylabel("average speed v_avg (sqrt(g l))")
    a2.set_ylabel("average acceleration (g)")
    a2.legend(fontsize=8)
    fig.suptitle("Fig. 2.31: limit cycle at alpha = pi/7, 2J = 0.5")
    return fig
