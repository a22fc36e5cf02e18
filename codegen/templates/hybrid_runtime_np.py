# ---- pdtk hybrid runtime (embedded; the same for every model) ---------------------------------
# Dormand-Prince 5(4), vectorized over a leading batch axis: every element has its own time, step
# size and status. Event location and resets follow the C runtime exactly: a guard fires when
# direction*g goes from <= 0 to > 0 within an accepted step; the event time is refined by a
# bracketed Newton iteration on the step length, each trial an exact RK step from the step start.

STATUS = {
    0: "ok",
    1: "invalid parameters",
    2: "no event within t_max or the step budget",
    3: "non-finite state",
    4: "step size underflow",
    5: "invalid initial state or options",
    6: "the flow ended at an event that does not return to the section (e.g. a fall)",
}
OK, ERR_PARAMS, NO_EVENT, NONFINITE, STEP_UNDERFLOW, BAD_INPUT, NO_RETURN = range(7)

_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
_B1, _B3, _B4, _B5, _B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
_E1, _E3, _E4, _E5, _E6, _E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                                22.0 / 525.0, -1.0 / 40.0)
_EPS = numpy.finfo(float).eps


def _rk_step(y, k1, h, p):
    """One Dormand-Prince step per element (h has one entry per row of y)."""
    hh = h[:, None]
    k2 = rhs(y + hh * (_A21 * k1), p)
    k3 = rhs(y + hh * (_A31 * k1 + _A32 * k2), p)
    k4 = rhs(y + hh * (_A41 * k1 + _A42 * k2 + _A43 * k3), p)
    k5 = rhs(y + hh * (_A51 * k1 + _A52 * k2 + _A53 * k3 + _A54 * k4), p)
    k6 = rhs(y + hh * (_A61 * k1 + _A62 * k2 + _A63 * k3 + _A64 * k4 + _A65 * k5), p)
    y5 = y + hh * (_B1 * k1 + _B3 * k3 + _B4 * k4 + _B5 * k5 + _B6 * k6)
    k7 = rhs(y5, p)
    err = hh * (_E1 * k1 + _E3 * k3 + _E4 * k4 + _E5 * k5 + _E6 * k6 + _E7 * k7)
    return y5, k7, err


def _guards(y, p):
    if not GUARD_FUNCTIONS:  # a pure flow
        return numpy.zeros(y.shape[:-1] + (0,))
    return numpy.stack([numpy.broadcast_to(g(y, p), y.shape[:-1]) for g in GUARD_FUNCTIONS], axis=-1)


def _segment_guards(y, p):
    """Guards at a segment start; values within rounding of zero count as exactly on the guard."""
    g = _guards(y, p)
    tiny = 64.0 * _EPS * numpy.maximum(numpy.max(numpy.abs(y), axis=-1), 1.0)
    return numpy.where(numpy.abs(g) <= tiny[:, None], 0.0, g)


def _initial_step(y0, f0, p, rtol, atol):
    sk = atol + rtol * numpy.abs(y0)
    d0 = numpy.sqrt(numpy.mean((y0 / sk) ** 2, axis=-1))
    d1 = numpy.sqrt(numpy.mean((f0 / sk) ** 2, axis=-1))
    with numpy.errstate(divide="ignore", invalid="ignore"):
        h0 = numpy.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / d1)
        f1 = rhs(y0 + h0[:, None] * f0, p)
        d2 = numpy.sqrt(numpy.mean(((f1 - f0) / sk) ** 2, axis=-1)) / h0
        h1 = numpy.where((d1 <= 1e-15) & (d2 <= 1e-15), numpy.maximum(1e-6, h0 * 1e-3),
                         (0.01 / numpy.maximum(d1, d2)) ** 0.2)
    return numpy.minimum(100.0 * h0, h1)


def _locate(k, y0, k1, h, g0, g1, t, p):
    """Event time s in (0, h] and state for guard k, for each row (bracketed Newton)."""
    d = float(DIRECTIONS[k])
    guard, rate = GUARD_FUNCTIONS[k], GUARD_RATE_FUNCTIONS[k]
    lo = numpy.zeros_like(h)
    hi = h.copy()
    with numpy.errstate(divide="ignore", invalid="ignore"):
        s = numpy.where(g0 == g1, 0.5 * h, h * (g0 / (g0 - g1)))
    s = numpy.where((s > lo) & (s < hi), s, 0.5 * (lo + hi))
    todo = numpy.ones(h.shape, dtype=bool)
    for _ in range(60):
        idx = numpy.nonzero(todo)[0]
        if idx.size == 0:
            break
        pi = p[idx]
        ys, _, _ = _rk_step(y0[idx], k1[idx], s[idx], pi)
        gs = numpy.broadcast_to(guard(ys, pi), idx.shape)
        past = d * gs > 0.0
        hi[idx] = numpy.where(past, s[idx], hi[idx])
        lo[idx] = numpy.where(past, lo[idx], s[idx])
        r = numpy.broadcast_to(rate(ys, pi), idx.shape)
        with numpy.errstate(divide="ignore", invalid="ignore"):
            s_new = numpy.where(r != 0.0, s[idx] - gs / r, 0.5 * (lo[idx] + hi[idx]))
        bad = ~((s_new > lo[idx]) & (s_new < hi[idx]))
        s_new = numpy.where(bad, 0.5 * (lo[idx] + hi[idx]), s_new)
        scale = numpy.abs(t[idx]) + numpy.abs(s[idx])
        done = ((numpy.abs(s_new - s[idx]) <= 4.0 * _EPS * scale)
                | (hi[idx] - lo[idx] <= 4.0 * _EPS * (numpy.abs(t[idx]) + hi[idx])))
        s[idx] = numpy.where(gs == 0.0, s[idx], s_new)
        todo[idx] = ~(done | (gs == 0.0))
    y_ev, _, _ = _rk_step(y0, k1, s, p)
    return s, y_ev


def _batch(x, p, width):
    x = numpy.asarray(x, dtype=float)
    p = numpy.asarray(p, dtype=float)
    single = x.ndim == 1
    x2 = numpy.atleast_2d(x)
    if x2.shape[-1] != width:
        raise ValueError(f"state must have {width} components on its last axis; got shape {x.shape}")
    if p.shape[-1] != len(PARAMS):
        raise ValueError(f"parameters must have {len(PARAMS)} components ({', '.join(PARAMS)}); got {p.shape}")
    b = max(x2.shape[0], numpy.atleast_2d(p).shape[0])
    x2 = numpy.array(numpy.broadcast_to(x2, (b, width)))
    p2 = numpy.array(numpy.broadcast_to(numpy.atleast_2d(p), (b, len(PARAMS))))
    return x2, p2, single


def _run(y, p, rtol, atol, t_max, max_steps, h_init, on_terminal=None):
    """The integration loop shared by ``flow`` and ``orbit``.

    Without ``on_terminal`` an element stops at its first terminal event (state before the reset).
    With it, ``on_terminal(rows, y_event, guards, p_rows)`` returns ``(done, y_next)``: elements
    not done restart from ``y_next`` at t = 0 with a fresh step budget, so the batch stays full.
    Returns ``(out, t, guard, status)`` per row.
    """
    nb = y.shape[0]
    t = numpy.zeros(nb)
    guard = numpy.full(nb, -1, dtype=int)
    status = numpy.full(nb, -1, dtype=int)
    out = y.copy()
    bad_params = ~params_valid(p)
    bad_input = ~numpy.all(numpy.isfinite(y), axis=-1)
    if not (rtol > 0 and atol > 0 and t_max > 0 and max_steps > 0):
        bad_input[:] = True
    status[bad_params] = ERR_PARAMS
    status[bad_input & ~bad_params] = BAD_INPUT
    act = numpy.nonzero(status < 0)[0]
    ya, pa = y[act], p[act]
    ta = numpy.zeros(act.size)
    with numpy.errstate(all="ignore"):
        k1 = rhs(ya, pa)
        g0 = _segment_guards(ya, pa)
    steps = numpy.zeros(act.size, dtype=numpy.int64)
    rejected = numpy.zeros(act.size, dtype=bool)
    if h_init > 0:
        h = numpy.full(act.size, float(h_init))
    else:
        with numpy.errstate(all="ignore"):
            h = _initial_step(ya, k1, pa, rtol, atol)
    directions = numpy.asarray(DIRECTIONS, dtype=float)
    terminal = numpy.asarray((*TERMINAL, False), dtype=bool)  # index -1 (no event) reads the sentinel

    def finish(mask, code, x_fin, t_fin, g_fin):
        nonlocal act, ya, pa, ta, k1, g0, steps, rejected, h
        sel = act[mask]
        out[sel] = x_fin
        t[sel] = t_fin
        guard[sel] = g_fin
        status[sel] = code
        keep = ~mask
        act, ya, pa, ta, k1, g0 = act[keep], ya[keep], pa[keep], ta[keep], k1[keep], g0[keep]
        steps, rejected, h = steps[keep], rejected[keep], h[keep]

    while act.size:
        over = (steps >= max_steps) | (ta >= t_max)
        if over.any():
            finish(over, NO_EVENT, ya[over], ta[over], -1)
            if not act.size:
                break
        hmin = 16.0 * _EPS * numpy.maximum(numpy.abs(ta), 1.0)
        h = numpy.minimum(h, t_max - ta)
        with numpy.errstate(all="ignore"):
            y5, k7, err = _rk_step(ya, k1, h, pa)
            finite = numpy.all(numpy.isfinite(y5), axis=-1) & numpy.all(numpy.isfinite(k7), axis=-1)
            sk = atol + rtol * numpy.maximum(numpy.abs(ya), numpy.abs(y5))
            e = numpy.where(finite, numpy.sqrt(numpy.mean((err / sk) ** 2, axis=-1)), 1e10)
        steps += 1
        accept = e <= 1.0
        # -- events on accepted steps
        g1 = g0.copy()
        fired = numpy.full(act.size, -1, dtype=int)
        s_fire = numpy.zeros(act.size)
        y_fire = None
        restart = numpy.zeros(act.size, dtype=bool)
        acc = numpy.nonzero(accept)[0]
        if acc.size:
            with numpy.errstate(all="ignore"):
                g1[acc] = _guards(y5[acc], pa[acc])
            for k in range(len(GUARD_FUNCTIONS)):
                d = directions[k]
                trig = acc[(d * g0[acc, k] <= 0.0) & (d * g1[acc, k] > 0.0)]
                if not trig.size:
                    continue
                if y_fire is None:
                    y_fire = y5.copy()
                on = d * g0[trig, k] == 0.0
                s_k = numpy.zeros(trig.size)
                y_k = ya[trig].copy()
                if on.any():
                    ton = trig[on]
                    leaving = d * numpy.broadcast_to(GUARD_RATE_FUNCTIONS[k](ya[ton], pa[ton]), ton.shape) < 0.0
                    retry = leaving & (h[ton] > hmin[ton])
                    restart[ton[retry]] = True
                if (~on).any():
                    toff = trig[~on]
                    with numpy.errstate(all="ignore"):
                        s_off, y_off = _locate(k, ya[toff], k1[toff], h[toff], g0[toff, k], g1[toff, k],
                                               ta[toff], pa[toff])
                    s_k[~on] = s_off
                    y_k[~on] = y_off
                armed = numpy.broadcast_to(ARMED_FUNCTIONS[k](y_k, pa[trig]), trig.shape) > 0.0
                better = armed & ~restart[trig] & ((fired[trig] < 0) | (s_k < s_fire[trig]))
                sel = trig[better]
                fired[sel] = k
                s_fire[sel] = s_k[better]
                y_fire[sel] = y_k[better]
        fired[restart] = -1
        ev = fired >= 0
        te = ev & terminal[numpy.maximum(fired, 0)]
        nt = numpy.nonzero(ev & ~te)[0]
        # non-terminal events: reset and continue within this flow
        for k in numpy.unique(fired[nt]):
            sel = nt[fired[nt] == k]
            ya[sel] = RESET_FUNCTIONS[k](y_fire[sel], pa[sel])
        if nt.size:
            ta[nt] = ta[nt] + s_fire[nt]
            with numpy.errstate(all="ignore"):
                k1[nt] = rhs(ya[nt], pa[nt])
                g0[nt] = _segment_guards(ya[nt], pa[nt])
            rejected[nt] = False
        move = numpy.nonzero(accept & ~ev & ~restart)[0]
        ta[move] += h[move]
        ya[move], k1[move], g0[move] = y5[move], k7[move], g1[move]
        h[restart] *= 0.25
        upd = ~ev & ~restart
        if te.any():
            if on_terminal is None:
                finish(te, OK, y_fire[te], ta[te] + s_fire[te], fired[te])
                e, accept, upd, hmin = e[~te], accept[~te], upd[~te], hmin[~te]
            else:
                rows = numpy.nonzero(te)[0]
                done, y_next = on_terminal(act[rows], y_fire[rows], fired[rows], pa[rows])
                bad = ~numpy.all(numpy.isfinite(y_next), axis=-1)
                guard[act[rows]] = fired[rows]
                t[act[rows]] = ta[rows] + s_fire[rows]
                cont = rows[~done & ~bad]
                ya[cont] = y_next[~done & ~bad]
                ta[cont] = 0.0
                steps[cont] = 0
                rejected[cont] = False
                with numpy.errstate(all="ignore"):
                    k1[cont] = rhs(ya[cont], pa[cont])
                    g0[cont] = _segment_guards(ya[cont], pa[cont])
                stop_ok = numpy.zeros(act.size, dtype=bool)
                stop_ok[rows[done & ~bad]] = True
                stop_bad = numpy.zeros(act.size, dtype=bool)
                stop_bad[rows[bad]] = True
                y_out = ya.copy()
                y_out[rows] = y_next
                tt = t[act]
                if stop_bad.any():
                    finish(stop_bad, NONFINITE, y_out[stop_bad], tt[stop_bad], fired[stop_bad])
                    keep = ~stop_bad
                    e, accept, upd, hmin, stop_ok = e[keep], accept[keep], upd[keep], hmin[keep], stop_ok[keep]
                    y_out, tt, fired = y_out[keep], tt[keep], fired[keep]
                if stop_ok.any():
                    finish(stop_ok, OK, y_out[stop_ok], tt[stop_ok], fired[stop_ok])
                    keep = ~stop_ok
                    e, accept, upd, hmin = e[keep], accept[keep], upd[keep], hmin[keep]
        if not act.size:
            break
        with numpy.errstate(divide="ignore"):
            fac = numpy.where(e > 0.0, 0.9 * e ** -0.2, 10.0)
        fac = numpy.clip(fac, 0.2, 10.0)
        fac = numpy.where(~accept | rejected, numpy.minimum(fac, 1.0), fac)
        h = numpy.where(upd, h * fac, h)
        rejected = numpy.where(upd, ~accept, rejected)
        under = (h < hmin) & (ta < t_max)  # at t_max the element ends above, whatever h is
        if under.any():
            finish(under, STEP_UNDERFLOW, ya[under], ta[under], -1)
    return out, t, guard, status


def flow(x0, p, rtol=1e-10, atol=1e-12, t_max=1000.0, max_steps=1000000, h_init=0.0):
    """Integrate each state to its first terminal event (no reset).

    Returns ``(x_event, t, guard, status)``: the state at the event, the event time, the index of
    the guard that fired (-1 if none) and a status code (see ``STATUS``).
    """
    y, p, single = _batch(x0, p, NX)
    out, t, guard, status = _run(y, p, rtol, atol, t_max, max_steps, h_init)
    if single:
        return out[0], t[0], int(guard[0]), int(status[0])
    return out, t, guard, status


def _apply_resets(x, guards, p):
    out = x.copy()
    for k in range(len(RESET_FUNCTIONS)):
        sel = guards == k
        if sel.any():
            out[sel] = RESET_FUNCTIONS[k](x[sel], p[sel])
    return out


def orbit(s0, p, max_maps=100, tol=1e-10, settle=2, rtol=1e-10, atol=1e-12, t_max=1000.0, max_steps=1000000,
          h_init=0.0):
    """Iterate the section map from ``s0`` until ``settle`` successive steps each move less than
    ``tol`` (relative to 1 + |s|), or ``max_maps`` steps are taken. (One small step is not enough:
    an orbit can pass slowly near a fixed point it does not go to.) Every element integrates on its
    own schedule, so the batch stays full (no waiting for the slowest element at each iterate).

    Returns ``(s_last, maps, converged, status)``.
    """
    if from_section is None:
        raise ValueError(f"model {MODEL!r} declares no Poincare-section chart")
    s0 = numpy.asarray(s0, dtype=float)
    single = s0.ndim == 1
    s2 = numpy.atleast_2d(s0)
    x, pb, _ = _batch(from_section(s2, numpy.asarray(p, dtype=float)), p, NX)
    s_prev = numpy.array(numpy.broadcast_to(s2, (x.shape[0], s2.shape[-1])))
    maps = numpy.zeros(x.shape[0], dtype=int)
    quiet = numpy.zeros(x.shape[0], dtype=int)  # consecutive small steps
    converged = numpy.zeros(x.shape[0], dtype=bool)

    returns = numpy.asarray((*RETURNS, True), dtype=bool)

    def on_terminal(rows, y_ev, guards, p_rows):
        x_plus = _apply_resets(y_ev, guards, p_rows)
        x_plus[~returns[guards]] = numpy.nan  # ends the element (reported as NONFINITE, then relabelled)
        back = returns[guards]  # a fall ends the element; s_prev keeps its last section point
        s_new = to_section(x_plus, p_rows)
        maps[rows] += back
        small = numpy.max(numpy.abs(s_new - s_prev[rows]), axis=-1) <= tol * (1.0 + numpy.max(numpy.abs(s_new), axis=-1))
        quiet[rows] = numpy.where(small, quiet[rows] + 1, 0)
        conv = quiet[rows] >= settle
        s_prev[rows] = numpy.where(back[:, None], s_new, s_prev[rows])
        converged[rows] = conv
        return conv | (maps[rows] >= max_maps), x_plus

    _, _, last_guard, status = _run(x, pb, rtol, atol, t_max, max_steps, h_init, on_terminal)
    status = numpy.where((status == NONFINITE) & ~returns[numpy.maximum(last_guard, 0)] & (last_guard >= 0),
                         NO_RETURN, status)
    if single:
        return s_prev[0], int(maps[0]), bool(converged[0]), int(status[0])
    return s_prev, maps, converged, status


def return_map(x, p, rtol=1e-10, atol=1e-12, t_max=1000.0, max_steps=1000000, h_init=0.0):
    """One step of the return map: flow to the first terminal event, then apply its reset.

    Returns ``(x_next, t, guard, status)``; where ``status != 0`` the state is the last one reached.
    """
    xe, t, guard, status = flow(x, p, rtol, atol, t_max, max_steps, h_init)
    returns = numpy.asarray((*RETURNS, True), dtype=bool)
    if numpy.ndim(status) == 0:
        if status == OK and not returns[guard]:
            status = NO_RETURN
        if status == OK:
            xe = RESET_FUNCTIONS[guard](xe, numpy.asarray(p, dtype=float))
            if not numpy.all(numpy.isfinite(xe)):
                status = NONFINITE
        return xe, t, guard, status
    _, pb, _ = _batch(numpy.atleast_2d(x), p, NX)
    pb = numpy.broadcast_to(pb, (xe.shape[0], pb.shape[-1]))
    status = numpy.where((status == OK) & ~returns[numpy.maximum(guard, 0)], NO_RETURN, status)
    ok = status == OK
    xn = xe.copy()
    xn[ok] = _apply_resets(xe[ok], guard[ok], pb[ok])
    status = numpy.where((status == OK) & ~numpy.all(numpy.isfinite(xn), axis=-1), NONFINITE, status)
    return xn, t, guard, status


def section_map(s, p, rtol=1e-10, atol=1e-12, t_max=1000.0, max_steps=1000000, h_init=0.0):
    """The return map in section coordinates: ``s -> to_section(return_map(from_section(s)))``."""
    if from_section is None:
        raise ValueError(f"model {MODEL!r} declares no Poincare-section chart")
    s = numpy.asarray(s, dtype=float)
    x = from_section(s, numpy.asarray(p, dtype=float))
    xn, t, guard, status = return_map(x, p, rtol, atol, t_max, max_steps, h_init)
    return to_section(xn, numpy.asarray(p, dtype=float)), t, guard, status


def trajectory(x0, p, times, rtol=1e-10, atol=1e-12, max_steps=1000000, h_init=0.0):
    """The state at each of the non-decreasing ``times`` (from ``x0`` at t = 0), integrated from one
    time to the next. Non-terminal events reset and go on; a terminal event ends an element early.

    Returns ``(xs, reached, status)``: xs of shape (..., len(times), nx) (NaN where not reached),
    the number of times reached and a status code per element (``OK`` also when a terminal event
    ended it early).
    """
    times = numpy.asarray(times, dtype=float)
    if times.ndim != 1 or not numpy.all(numpy.isfinite(times)) or numpy.any(numpy.diff(times) < 0) or (
            times.size and times[0] < 0):
        raise ValueError("times must be finite, non-decreasing and >= 0")
    y, p, single = _batch(x0, p, NX)
    xs = numpy.full((y.shape[0], times.size, NX), numpy.nan)
    reached = numpy.zeros(y.shape[0], dtype=int)
    status = numpy.full(y.shape[0], OK, dtype=int)
    act = numpy.arange(y.shape[0])
    t = 0.0
    for k, tk in enumerate(times):
        dt = tk - t
        if dt > 0 and act.size:
            out, t_end, _, st = _run(y[act], p[act], rtol, atol, dt, max_steps, h_init)
            ok = (st == NO_EVENT) & (t_end >= dt)
            failed = ~ok & (st != OK)  # OK here means a terminal event ended the element early
            status[act[failed]] = st[failed]
            y[act[ok]] = out[ok]
            act = act[ok]
        elif not act.size:
            break
        xs[act, k] = y[act]
        reached[act] = k + 1
        t = tk
    if single:
        return xs[0], int(reached[0]), int(status[0])
    return xs, reached, status
