/* ---- pdtk hybrid runtime (embedded; the same for every model) ------------------------------
 * Dormand-Prince 5(4) with error control (Hairer's norm), event location on each accepted step
 * (bracketed Newton on the step length, each trial an exact RK step from the step start, so the
 * event state is as accurate as a regular step), resets applied at terminal and non-terminal
 * guards. A guard fires when direction*g goes from <= 0 to > 0 within an accepted step; starting
 * exactly on a guard and moving away from it does not fire. Limitation (as in scipy's solve_ivp):
 * a guard crossed twice inside one step is missed.
 */

#define PDTK_SAFETY 0.9
#define PDTK_FAC_MIN 0.2
#define PDTK_FAC_MAX 10.0
#define PDTK_EPS 2.220446049250313e-16

static const double pdtk_c2 = 1.0 / 5.0, pdtk_c3 = 3.0 / 10.0, pdtk_c4 = 4.0 / 5.0, pdtk_c5 = 8.0 / 9.0;
static const double pdtk_a21 = 1.0 / 5.0;
static const double pdtk_a31 = 3.0 / 40.0, pdtk_a32 = 9.0 / 40.0;
static const double pdtk_a41 = 44.0 / 45.0, pdtk_a42 = -56.0 / 15.0, pdtk_a43 = 32.0 / 9.0;
static const double pdtk_a51 = 19372.0 / 6561.0, pdtk_a52 = -25360.0 / 2187.0, pdtk_a53 = 64448.0 / 6561.0,
                    pdtk_a54 = -212.0 / 729.0;
static const double pdtk_a61 = 9017.0 / 3168.0, pdtk_a62 = -355.0 / 33.0, pdtk_a63 = 46732.0 / 5247.0,
                    pdtk_a64 = 49.0 / 176.0, pdtk_a65 = -5103.0 / 18656.0;
static const double pdtk_b1 = 35.0 / 384.0, pdtk_b3 = 500.0 / 1113.0, pdtk_b4 = 125.0 / 192.0,
                    pdtk_b5 = -2187.0 / 6784.0, pdtk_b6 = 11.0 / 84.0;
static const double pdtk_e1 = 71.0 / 57600.0, pdtk_e3 = -71.0 / 16695.0, pdtk_e4 = 71.0 / 1920.0,
                    pdtk_e5 = -17253.0 / 339200.0, pdtk_e6 = 22.0 / 525.0, pdtk_e7 = -1.0 / 40.0;

void @PREFIX@_default_options(struct @PREFIX@_options *opt)
{
    opt->rtol = 1e-10;
    opt->atol = 1e-12;
    opt->t_max = 1000.0;
    opt->h_init = 0.0;
    opt->max_steps = 1000000L;
}

const char *@PREFIX@_status_message(int status)
{
    switch (status) {
    case @PREFIXU@_OK: return "ok";
    case @PREFIXU@_ERR_PARAMS: return "invalid parameters";
    case @PREFIXU@_NO_EVENT: return "no event within t_max or the step budget";
    case @PREFIXU@_NONFINITE: return "non-finite state";
    case @PREFIXU@_STEP_UNDERFLOW: return "step size underflow";
    case @PREFIXU@_BAD_INPUT: return "invalid initial state or options";
    case @PREFIXU@_NO_RETURN: return "the flow ended at an event that does not return to the section (e.g. a fall)";
    default: return "unknown status";
    }
}

/* One Dormand-Prince step of size h from (y, k1 = f(y)). Writes y5, k7 = f(y5) and the error
 * estimate err (h times the embedded difference). */
static void @PREFIX@_rk_step(const struct @PREFIX@_params *p, const double *y, const double *k1, double h,
                             double *y5, double *k7, double *err)
{
    double k2[@NX@], k3[@NX@], k4[@NX@], k5[@NX@], k6[@NX@], w[@NX@];
    int i;
    for (i = 0; i < @NX@; ++i) w[i] = y[i] + h * (pdtk_a21 * k1[i]);
    @PREFIX@_rhs_impl(p, w, k2);
    for (i = 0; i < @NX@; ++i) w[i] = y[i] + h * (pdtk_a31 * k1[i] + pdtk_a32 * k2[i]);
    @PREFIX@_rhs_impl(p, w, k3);
    for (i = 0; i < @NX@; ++i) w[i] = y[i] + h * (pdtk_a41 * k1[i] + pdtk_a42 * k2[i] + pdtk_a43 * k3[i]);
    @PREFIX@_rhs_impl(p, w, k4);
    for (i = 0; i < @NX@; ++i)
        w[i] = y[i] + h * (pdtk_a51 * k1[i] + pdtk_a52 * k2[i] + pdtk_a53 * k3[i] + pdtk_a54 * k4[i]);
    @PREFIX@_rhs_impl(p, w, k5);
    for (i = 0; i < @NX@; ++i)
        w[i] = y[i] + h * (pdtk_a61 * k1[i] + pdtk_a62 * k2[i] + pdtk_a63 * k3[i] + pdtk_a64 * k4[i]
                           + pdtk_a65 * k5[i]);
    @PREFIX@_rhs_impl(p, w, k6);
    for (i = 0; i < @NX@; ++i)
        y5[i] = y[i] + h * (pdtk_b1 * k1[i] + pdtk_b3 * k3[i] + pdtk_b4 * k4[i] + pdtk_b5 * k5[i]
                            + pdtk_b6 * k6[i]);
    @PREFIX@_rhs_impl(p, y5, k7);
    for (i = 0; i < @NX@; ++i)
        err[i] = h * (pdtk_e1 * k1[i] + pdtk_e3 * k3[i] + pdtk_e4 * k4[i] + pdtk_e5 * k5[i] + pdtk_e6 * k6[i]
                      + pdtk_e7 * k7[i]);
    (void)pdtk_c2; (void)pdtk_c3; (void)pdtk_c4; (void)pdtk_c5;
}

static double @PREFIX@_error_norm(const double *y0, const double *y1, const double *err, double rtol,
                                  double atol)
{
    double sum = 0.0;
    int i;
    for (i = 0; i < @NX@; ++i) {
        double a = fabs(y0[i]), b = fabs(y1[i]);
        double sk = atol + rtol * (a > b ? a : b);
        double r = err[i] / sk;
        sum += r * r;
    }
    return sqrt(sum / @NX@);
}

/* Guards at the start of a segment (initial state, or just after a reset) that are within rounding
 * of zero count as exactly on the guard: a reset that lands 1e-16 on the far side must not hide the
 * next crossing of that guard. */
static void @PREFIX@_segment_guards(const struct @PREFIX@_params *p, const double *y, double *g)
{
    double scale = 1.0, tiny;
    int i, k;
    for (i = 0; i < @NX@; ++i)
        if (fabs(y[i]) > scale) scale = fabs(y[i]);
    tiny = 64.0 * PDTK_EPS * scale;
    for (k = 0; k < @NG@; ++k) {
        g[k] = @PREFIX@_guard_impl(p, k, y);
        if (fabs(g[k]) <= tiny) g[k] = 0.0;
    }
}

static int @PREFIX@_all_finite(const double *y)
{
    int i;
    for (i = 0; i < @NX@; ++i)
        if (!isfinite(y[i])) return 0;
    return 1;
}

/* Hairer's starting step size. */
static double @PREFIX@_initial_step(const struct @PREFIX@_params *p, const double *y0, const double *f0,
                                    double rtol, double atol)
{
    double d0 = 0.0, d1 = 0.0, d2 = 0.0, h0, h1, y1[@NX@], f1[@NX@];
    int i;
    for (i = 0; i < @NX@; ++i) {
        double sk = atol + rtol * fabs(y0[i]);
        d0 += (y0[i] / sk) * (y0[i] / sk);
        d1 += (f0[i] / sk) * (f0[i] / sk);
    }
    d0 = sqrt(d0 / @NX@);
    d1 = sqrt(d1 / @NX@);
    h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    for (i = 0; i < @NX@; ++i) y1[i] = y0[i] + h0 * f0[i];
    @PREFIX@_rhs_impl(p, y1, f1);
    for (i = 0; i < @NX@; ++i) {
        double sk = atol + rtol * fabs(y0[i]);
        double r = (f1[i] - f0[i]) / sk;
        d2 += r * r;
    }
    d2 = sqrt(d2 / @NX@) / h0;
    if (d1 <= 1e-15 && d2 <= 1e-15)
        h1 = (h0 * 1e-3 > 1e-6) ? h0 * 1e-3 : 1e-6;
    else
        h1 = pow(0.01 / (d1 > d2 ? d1 : d2), 0.2);
    return (100.0 * h0 < h1) ? 100.0 * h0 : h1;
}

/* Locate the zero of guard k inside the accepted step [0, h] from (y0, k1): bracketed Newton on
 * the step length s, with g(s) from an exact RK step and g'(s) from the guard's rate. */
static double @PREFIX@_locate(const struct @PREFIX@_params *p, int k, const double *y0, const double *k1,
                              double h, double g0, double g1, double t, double *y_ev)
{
    const double d = (double)@PREFIX@_direction[k];
    double lo = 0.0, hi = h, s, k7[@NX@], err[@NX@];
    int it;
    s = (g0 == g1) ? 0.5 * h : h * (g0 / (g0 - g1));
    if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
    for (it = 0; it < 60; ++it) {
        double gs, rate, s_new;
        @PREFIX@_rk_step(p, y0, k1, s, y_ev, k7, err);
        gs = @PREFIX@_guard_impl(p, k, y_ev);
        if (d * gs > 0.0) hi = s; else lo = s;
        if (gs == 0.0) return s;
        rate = @PREFIX@_guard_rate_impl(p, k, y_ev);
        s_new = (rate != 0.0) ? s - gs / rate : 0.5 * (lo + hi);
        if (!(s_new > lo && s_new < hi)) s_new = 0.5 * (lo + hi);
        if (fabs(s_new - s) <= 4.0 * PDTK_EPS * (fabs(t) + fabs(s)) || hi - lo <= 4.0 * PDTK_EPS * (fabs(t) + hi)) {
            s = s_new;
            break;
        }
        s = s_new;
    }
    @PREFIX@_rk_step(p, y0, k1, s, y_ev, k7, err);
    return s;
}

int @PREFIX@_flow(const struct @PREFIX@_params *p, const struct @PREFIX@_options *opt, const double *x0,
                  double *x_event, struct @PREFIX@_event *ev)
{
    double t = 0.0, h, y[@NX@], k1[@NX@], y5[@NX@], k7[@NX@], err[@NX@], g0[@NGA@], g1[@NGA@];
    double hmin;
    long steps = 0;
    int i, k, rejected = 0;
    if (ev) { ev->guard = -1; ev->t = 0.0; ev->steps = 0; ev->events = 0; }
    if (@PREFIX@_check_params(p) != 0) return @PREFIXU@_ERR_PARAMS;
    if (!@PREFIX@_all_finite(x0) || !(opt->rtol > 0.0) || !(opt->atol > 0.0) || !(opt->t_max > 0.0)
        || opt->max_steps <= 0)
        return @PREFIXU@_BAD_INPUT;
    for (i = 0; i < @NX@; ++i) y[i] = x0[i];
    @PREFIX@_rhs_impl(p, y, k1);
    if (!@PREFIX@_all_finite(k1)) return @PREFIXU@_NONFINITE;
    @PREFIX@_segment_guards(p, y, g0);
    h = opt->h_init > 0.0 ? opt->h_init : @PREFIX@_initial_step(p, y, k1, opt->rtol, opt->atol);
    while (1) {
        double e, fac;
        int accept, fired = -1;
        double s_fire = 0.0, y_fire[@NX@] = {0};
        if (steps >= opt->max_steps || t >= opt->t_max) {
            for (i = 0; i < @NX@; ++i) x_event[i] = y[i];
            if (ev) { ev->t = t; ev->steps = steps; }
            return @PREFIXU@_NO_EVENT;
        }
        hmin = 16.0 * PDTK_EPS * (fabs(t) > 1.0 ? fabs(t) : 1.0);
        if (h > opt->t_max - t) h = opt->t_max - t;
        @PREFIX@_rk_step(p, y, k1, h, y5, k7, err);
        ++steps;
        if (!@PREFIX@_all_finite(y5) || !@PREFIX@_all_finite(k7)) {
            e = 1e10; /* reject and shrink */
        } else {
            e = @PREFIX@_error_norm(y, y5, err, opt->rtol, opt->atol);
        }
        accept = e <= 1.0;
        if (accept) {
            int restart = 0;
            for (k = 0; k < @NG@; ++k) {
                double d = (double)@PREFIX@_direction[k];
                g1[k] = @PREFIX@_guard_impl(p, k, y5);
                if (d * g0[k] <= 0.0 && d * g1[k] > 0.0) {
                    double s, y_ev[@NX@];
                    if (d * g0[k] == 0.0) {
                        /* started on the guard: moving away means it left and came back within
                         * this step, so retry shorter; moving into it means an event right now */
                        if (d * @PREFIX@_guard_rate_impl(p, k, y) < 0.0 && h > hmin) {
                            restart = 1;
                            break;
                        }
                        s = 0.0;
                        for (i = 0; i < @NX@; ++i) y_ev[i] = y[i];
                    } else {
                        s = @PREFIX@_locate(p, k, y, k1, h, g0[k], g1[k], t, y_ev);
                    }
                    if (!@PREFIX@_armed_impl(p, k, y_ev)) continue;
                    if (fired < 0 || s < s_fire) {
                        fired = k;
                        s_fire = s;
                        for (i = 0; i < @NX@; ++i) y_fire[i] = y_ev[i];
                    }
                }
            }
            if (restart) {
                h *= 0.25;
                continue;
            }
            if (fired >= 0) {
                t += s_fire;
                if (ev) { ev->events += 1; ev->guard = fired; ev->t = t; ev->steps = steps; }
                if (@PREFIX@_terminal[fired]) {
                    for (i = 0; i < @NX@; ++i) x_event[i] = y_fire[i];
                    return @PREFIXU@_OK;
                }
                @PREFIX@_reset_impl(p, fired, y_fire, y);
                if (!@PREFIX@_all_finite(y)) return @PREFIXU@_NONFINITE;
                @PREFIX@_rhs_impl(p, y, k1);
                @PREFIX@_segment_guards(p, y, g0);
                rejected = 0;
                continue;
            }
            t += h;
            for (i = 0; i < @NX@; ++i) { y[i] = y5[i]; k1[i] = k7[i]; }
            for (k = 0; k < @NG@; ++k) g0[k] = g1[k];
        }
        fac = (e > 0.0) ? PDTK_SAFETY * pow(e, -0.2) : PDTK_FAC_MAX;
        if (fac < PDTK_FAC_MIN) fac = PDTK_FAC_MIN;
        if (fac > PDTK_FAC_MAX) fac = PDTK_FAC_MAX;
        if (!accept && fac > 1.0) fac = 1.0;
        if (accept && rejected && fac > 1.0) fac = 1.0;
        rejected = !accept;
        h *= fac;
        if (h < hmin && t < opt->t_max) { /* (at t_max the loop ends above, whatever h is) */
            for (i = 0; i < @NX@; ++i) x_event[i] = y[i];
            if (ev) { ev->t = t; ev->steps = steps; }
            return @PREFIXU@_STEP_UNDERFLOW;
        }
    }
}

int @PREFIX@_return_map_opt(const struct @PREFIX@_params *p, const struct @PREFIX@_options *opt,
                            const double *x_in, double *x_out, struct @PREFIX@_event *ev)
{
    double xm[@NX@];
    struct @PREFIX@_event local;
    int status;
    if (!ev) ev = &local;
    status = @PREFIX@_flow(p, opt, x_in, xm, ev);
    if (status == @PREFIXU@_OK && !@PREFIX@_returns[ev->guard]) status = @PREFIXU@_NO_RETURN;
    if (status != @PREFIXU@_OK) {
        int i;
        for (i = 0; i < @NX@; ++i) x_out[i] = xm[i];
        return status;
    }
    @PREFIX@_reset_impl(p, ev->guard, xm, x_out);
    return @PREFIX@_all_finite(x_out) ? @PREFIXU@_OK : @PREFIXU@_NONFINITE;
}

int @PREFIX@_return_map(const struct @PREFIX@_params *p, const double *x_in, double *x_out)
{
    struct @PREFIX@_options opt;
    @PREFIX@_default_options(&opt);
    return @PREFIX@_return_map_opt(p, &opt, x_in, x_out, 0);
}

/* The state at each of n non-decreasing times (times[0] >= 0) on the flow from x0 at t = 0, as the
 * rows of xs (n x NX): integrated from one time to the next. Non-terminal events reset and go on;
 * a terminal event ends the trajectory early (its rows stay NAN). *reached counts the rows filled. */
int @PREFIX@_trajectory(const struct @PREFIX@_params *p, const struct @PREFIX@_options *opt, const double *x0,
                        long n, const double *times, double *xs, long *reached)
{
    struct @PREFIX@_options seg = *opt;
    struct @PREFIX@_event ev;
    double y[@NX@], t = 0.0;
    long k;
    int i, status;
    if (reached) *reached = 0;
    for (k = 0; k < n * @NX@; ++k) xs[k] = NAN;
    if (@PREFIX@_check_params(p) != 0) return @PREFIXU@_ERR_PARAMS;
    if (!@PREFIX@_all_finite(x0) || n < 0) return @PREFIXU@_BAD_INPUT;
    for (i = 0; i < @NX@; ++i) y[i] = x0[i];
    for (k = 0; k < n; ++k) {
        double dt = times[k] - t, *row = xs + k * @NX@;
        if (!isfinite(times[k]) || !(dt >= 0.0)) return @PREFIXU@_BAD_INPUT;
        if (dt > 0.0) {
            seg.t_max = dt;
            status = @PREFIX@_flow(p, &seg, y, row, &ev);
            if (status == @PREFIXU@_OK) { /* a terminal event before times[k] */
                for (i = 0; i < @NX@; ++i) row[i] = NAN;
                return @PREFIXU@_OK;
            }
            if (status != @PREFIXU@_NO_EVENT) return status;
            if (ev.t < dt) return @PREFIXU@_NO_EVENT; /* the step budget ran out */
        }
        for (i = 0; i < @NX@; ++i) {
            if (dt > 0.0) y[i] = row[i]; else row[i] = y[i];
        }
        t = times[k];
        if (reached) *reached = k + 1;
    }
    return @PREFIXU@_OK;
}
