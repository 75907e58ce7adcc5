"""The numba integrator of the dimensionless gear models (numbers in, numbers out).

Variable-step Runge-Kutta (the paper integrates with a variable-step fourth-order
method): the Runge-Kutta-Fehlberg 4(5) embedded pair, whose fourth-order solution
estimates the local error that controls the step while the fifth-order one is propagated
(local extrapolation: fewer steps for the same accuracy); ``fixed_steps > 0`` runs the
classical fourth-order RK4 with that many steps per period instead (convergence
studies). Optionally the kernel also carries the tangent matrix of the variational equations
(Mueller 1995) with saltation matrices at the state events (see ``_jacobian`` and the
``tangent`` argument of :func:`integrate`). The kernel

* lands exactly on every time event: the period boundaries (Poincare section), the
  segment boundaries of the tabulated stiffness / load shares / friction factors, and
  the start and end of every switching impact pulse;
* locates every state event (x = +-D) by bracketing and bisection on the step's cubic
  Hermite interpolant to round-off, re-integrates to the event time and polishes with
  Newton steps, so that x sits on the boundary to round-off;
* applies the boundary impact map there (rebound x' -> -e x' or entry x' -> e x') and
  restarts the step;
* ends chattering: a rebound slower than ``chatter_velocity`` makes the teeth stick
  (enter contact with x' = 0); and returns a status instead of looping (step budget).

State: x, v = x' and the contact mode (DISENGAGED, SURFACE, BACK of ``codes.Contact``). Only ``math``,
``numpy`` and the integer codes are used here.
"""

import math

import numpy as np

from geardyn.dynamics._jit import jit, jit_inline
from geardyn.dynamics.codes import Contact, ImpactKind, ModelKind, Outcome, Status

# the codes of geardyn.dynamics.codes as plain ints (compile-time constants for numba)
OK, MAX_STEPS, DIVERGED, STEP_UNDERFLOW = (int(c) for c in Status)
DISENGAGED, SURFACE, BACK = (int(c) for c in Contact)
IMPACT_FREE = int(ModelKind.IMPACT_FREE)
REBOUND, ENTER, STICK, PULSE_IN_CONTACT, PULSE_DISENGAGED = (int(c) for c in Outcome)
SURFACE_BOUNDARY, BACK_BOUNDARY = int(ImpactKind.SURFACE_BOUNDARY), int(ImpactKind.BACK_BOUNDARY)
# indices of the counts array
C_STEPS, C_REJECTED, C_LOG, C_MAX_RUN, C_STICKS, C_EVALS = 0, 1, 2, 3, 4, 5
# indices of the events array (state events of the sampled periods) and of the sums array
E_REBOUNDS, E_ENTRIES, E_STICKS, E_KINKS, E_LEAVES, E_GRAZING = range(6)
N_EVENTS = 6
S_TRACE, S_LOG_RESET = 0, 1
# polishing a state event: Newton steps, and the residual |x - D| / max(1, D) that ends them
NEWTON_STEPS, NEWTON_TOLERANCE = 4, 4e-16
# locating a state event: probes of the step's Hermite arc, bisections, and their resolution in theta
PROBES, BISECTIONS, THETA_RESOLUTION = 8, 80, 1e-16
# the step controller: first step (period / FIRST_STEPS), safety factor, the bounds of the
# step ratio, the error floor of a step that may grow, the smallest step (of the period)
FIRST_STEPS, SAFETY, SHRINK_MIN, GROW_MAX, ERROR_FLOOR, H_MIN = 64.0, 0.9, 0.2, 4.0, 1e-10, 1e-14
# the step ratio is SAFETY err^ORDER_EXPONENT, -1/5 for the fourth-order error estimate
ORDER_EXPONENT = -0.2
# a run has diverged beyond |x| = DIVERGED_X or when the tangent leaves the doubles; it has
# stalled after STALLS steps shorter than 1e-15 of the period
DIVERGED_X, DIVERGED_TANGENT, STALLS = 1e8, 1e300, 100
# the rounding of x = D in units of the machine epsilon (the sticking floor of a rebound)
ROUNDING_ULPS, EPSILON = 64.0, 2.220446049250313e-16

# the Runge-Kutta-Fehlberg 4(5) tableau (Fehlberg 1969): nodes C, stages A, fifth-order
# weights B (the solution propagated) and E = B - B* (the error estimate)
C2, C3, C4, C5, C6 = 0.25, 0.375, 12.0 / 13.0, 1.0, 0.5
A21 = 0.25
A31, A32 = 3.0 / 32.0, 9.0 / 32.0
A41, A42, A43 = 1932.0 / 2197.0, -7200.0 / 2197.0, 7296.0 / 2197.0
A51, A52, A53, A54 = 439.0 / 216.0, -8.0, 3680.0 / 513.0, -845.0 / 4104.0
A61, A62, A63, A64, A65 = -8.0 / 27.0, 2.0, -3544.0 / 2565.0, 1859.0 / 4104.0, -11.0 / 40.0
B1, B3, B4, B5, B6 = 16.0 / 135.0, 6656.0 / 12825.0, 28561.0 / 56430.0, -0.18, 2.0 / 55.0
E1, E3, E4, E5, E6 = 1.0 / 360.0, -128.0 / 4275.0, -2197.0 / 75240.0, 0.02, 2.0 / 55.0


@jit_inline
def _cheb(coef, seg, f, n, u):
    """Clenshaw evaluation at u in [-1, 1] of the first n terms of the Chebyshev series
    coef[seg, f, :]."""
    b1 = 0.0
    b2 = 0.0
    for k in range(n - 1, 0, -1):
        b1, b2 = 2.0 * u * b1 - b2 + coef[seg, f, k], b1
    return u * b1 - b2 + coef[seg, f, 0]


@jit_inline
def _segment_coordinate(phase, seg_a, seg_b):
    """u in [-1, 1] of a mesh phase on the table segment [seg_a, seg_b] (clipped)."""
    u = 2.0 * (phase - seg_a) / (seg_b - seg_a) - 1.0
    return min(1.0, max(-1.0, u))


@jit_inline
def _contact_weight(coef, length, seg, u):
    """h_e L_e + h_l L_l: the two pairs' load shares weighted by their friction factors,
    which multiply kbar f + xi x' in the impact model's meshing force."""
    return (_cheb(coef, seg, 3, length[seg, 3], u) * _cheb(coef, seg, 1, length[seg, 1], u)
            + _cheb(coef, seg, 4, length[seg, 4], u) * _cheb(coef, seg, 2, length[seg, 2], u))


@jit_inline
def _pair_forces(t, x, v, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, xi, backlash):
    """Meshing forces (entering pair, leaving pair), dimensionless."""
    phase = (t - t_start) / period
    u = _segment_coordinate(phase, seg_a, seg_b)
    kbar = _cheb(coef, seg, 0, length[seg, 0], u)
    if mode == SURFACE:
        fx = x - backlash
        sign = 1.0
    elif mode == BACK:
        fx = x + backlash
        sign = -1.0
    else:
        fx = 0.0
        sign = 0.0
    if model == IMPACT_FREE:
        return kbar * fx, 0.0
    if mode == DISENGAGED:
        return 0.0, 0.0
    elastic = kbar * fx + xi * v
    f0 = _cheb(coef, seg, 3, length[seg, 3], u) * _cheb(coef, seg, 1, length[seg, 1], u) * elastic
    f1 = _cheb(coef, seg, 4, length[seg, 4], u) * _cheb(coef, seg, 2, length[seg, 2], u) * elastic
    for j in range(pulses.shape[0]):
        if active[j]:
            local = (phase - pulses[j, 0]) / pulses[j, 1]
            if 0.0 <= local <= 1.0:
                p = sign * load * pulses[j, 2] * math.sin(math.pi * local)
                if pulses[j, 3] == 0.0:
                    f0 += p
                else:
                    f1 += p
    return f0, f1


@jit_inline
def _accel(t, x, v, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
           model, load, omega, xi, error, backlash, damp_free):
    """x'' of the model in its current contact mode."""
    excitation = load + error * omega * omega * math.cos(omega * t)
    f0, f1 = _pair_forces(t, x, v, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                          model, load, xi, backlash)
    acc = excitation - f0 - f1
    if model == IMPACT_FREE or (mode == DISENGAGED and damp_free):
        acc -= xi * v
    return acc


@jit
def _rk4(t, x, v, a0, h, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
         model, load, omega, xi, error, backlash, damp_free):
    """One classical RK4 step of size h from (x, v) with x'' = a0 at t; returns (x, v)."""
    k1x, k1v = v, a0
    x2, v2 = x + 0.5 * h * k1x, v + 0.5 * h * k1v
    k2x = v2
    k2v = _accel(t + 0.5 * h, x2, v2, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, omega, xi, error, backlash, damp_free)
    x3, v3 = x + 0.5 * h * k2x, v + 0.5 * h * k2v
    k3x = v3
    k3v = _accel(t + 0.5 * h, x3, v3, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, omega, xi, error, backlash, damp_free)
    x4, v4 = x + h * k3x, v + h * k3v
    k4x = v4
    k4v = _accel(t + h, x4, v4, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, omega, xi, error, backlash, damp_free)
    return x + h * (k1x + 2.0 * k2x + 2.0 * k3x + k4x) / 6.0, v + h * (k1v + 2.0 * k2v + 2.0 * k3v + k4v) / 6.0


@jit_inline
def _hermite(x0, v0, x1, v1, h, theta):
    """Cubic Hermite interpolant of x at t0 + theta h; returns (x, x')."""
    t2 = theta * theta
    t3 = t2 * theta
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + theta
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    x = h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1
    d00 = 6.0 * t2 - 6.0 * theta
    d10 = 3.0 * t2 - 4.0 * theta + 1.0
    d01 = -6.0 * t2 + 6.0 * theta
    d11 = 3.0 * t2 - 2.0 * theta
    xd = (d00 * x0 + d01 * x1) / h + d10 * v0 + d11 * v1
    return x, xd


@jit_inline
def _outside(x, mode, backlash):
    """+1 / -1 when x has left the region of ``mode`` through +D / -D, else 0."""
    if mode == SURFACE:
        return -1 if x < backlash else 0
    if mode == BACK:
        return 1 if x > -backlash else 0
    if x > backlash:
        return 1
    if x < -backlash:
        return -1
    return 0


@jit
def _first_exit(x0, v0, x1, v1, h, mode, backlash, probes):
    """theta in (0, 1] of the first exit of the Hermite arc from the mode's region, or -1."""
    prev = 0.0
    hit = -1.0
    for i in range(1, probes + 1):
        th = i / probes
        xi_, _ = _hermite(x0, v0, x1, v1, h, th)
        if _outside(xi_, mode, backlash) != 0:
            hit = th
            break
        prev = th
    if hit < 0.0:
        return -1.0
    lo, hi = prev, hit
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        xm, _ = _hermite(x0, v0, x1, v1, h, mid)
        if _outside(xm, mode, backlash) != 0:
            hi = mid
        else:
            lo = mid
        if hi - lo <= THETA_RESOLUTION:
            break
    return hi


@jit
def _polish_crossing(t, x, v, boundary, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                     model, load, omega, xi, error, backlash, damp_free, counts):
    """Newton's method on g(t) = x(t) - boundary from the state (x, v) at t near the
    crossing, each iterate integrated by one RK4 step of size -g / v: at most
    ``NEWTON_STEPS`` steps, until |g| is round-off (``NEWTON_TOLERANCE`` relative to D).
    Returns (t, v) at the crossing."""
    for _ in range(NEWTON_STEPS):
        g = x - boundary
        if v == 0.0 or abs(g) <= NEWTON_TOLERANCE * max(1.0, abs(boundary)):
            break
        step = -g / v
        a = _accel(t, x, v, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                   model, load, omega, xi, error, backlash, damp_free)
        x, v = _rk4(t, x, v, a, step, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                    model, load, omega, xi, error, backlash, damp_free)
        counts[C_EVALS] += 4
        t += step
    return t, v


@jit_inline
def _y2(y, h, k1):
    return y + h * A21 * k1


@jit_inline
def _y3(y, h, k1, k2):
    return y + h * (A31 * k1 + A32 * k2)


@jit_inline
def _y4(y, h, k1, k2, k3):
    return y + h * (A41 * k1 + A42 * k2 + A43 * k3)


@jit_inline
def _y5(y, h, k1, k2, k3, k4):
    return y + h * (A51 * k1 + A52 * k2 + A53 * k3 + A54 * k4)


@jit_inline
def _y6(y, h, k1, k2, k3, k4, k5):
    return y + h * (A61 * k1 + A62 * k2 + A63 * k3 + A64 * k4 + A65 * k5)


@jit_inline
def _y_new(y, h, k1, k3, k4, k5, k6):
    """The fifth-order solution of an RKF45 step."""
    return y + h * (B1 * k1 + B3 * k3 + B4 * k4 + B5 * k5 + B6 * k6)


@jit_inline
def _y_error(h, k1, k3, k4, k5, k6):
    """The difference of the fifth- and fourth-order solutions of an RKF45 step."""
    return h * (E1 * k1 + E3 * k3 + E4 * k4 + E5 * k5 + E6 * k6)


@jit
def _rkf45(t, x, v, a0, h, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
           model, load, omega, xi, error, backlash, damp_free):
    """One Runge-Kutta-Fehlberg 4(5) step: the fifth-order solution (x, v), which is the
    one propagated (local extrapolation), and its difference to the fourth-order one
    (ex, ev), the error estimate of the step."""
    k1x, k1v = v, a0
    x2, v2 = _y2(x, h, k1x), _y2(v, h, k1v)
    k2x = v2
    k2v = _accel(t + C2 * h, x2, v2, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, omega, xi, error, backlash, damp_free)
    x3, v3 = _y3(x, h, k1x, k2x), _y3(v, h, k1v, k2v)
    k3x = v3
    k3v = _accel(t + C3 * h, x3, v3, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, omega, xi, error, backlash, damp_free)
    x4, v4 = _y4(x, h, k1x, k2x, k3x), _y4(v, h, k1v, k2v, k3v)
    k4x = v4
    k4v = _accel(t + C4 * h, x4, v4, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses,
                 active, model, load, omega, xi, error, backlash, damp_free)
    x5, v5 = _y5(x, h, k1x, k2x, k3x, k4x), _y5(v, h, k1v, k2v, k3v, k4v)
    k5x = v5
    k5v = _accel(t + C5 * h, x5, v5, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, omega, xi, error, backlash, damp_free)
    x6, v6 = _y6(x, h, k1x, k2x, k3x, k4x, k5x), _y6(v, h, k1v, k2v, k3v, k4v, k5v)
    k6x = v6
    k6v = _accel(t + C6 * h, x6, v6, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                 model, load, omega, xi, error, backlash, damp_free)
    return (_y_new(x, h, k1x, k3x, k4x, k5x, k6x), _y_new(v, h, k1v, k3v, k4v, k5v, k6v),
            _y_error(h, k1x, k3x, k4x, k5x, k6x), _y_error(h, k1v, k3v, k4v, k5v, k6v))


@jit
def _boundary_impact(t, v, boundary, t_start, period, seg_a, seg_b, coef, length, seg, load, omega, error,
                     restitution, hysteresis, boundary_rule, chatter_velocity):
    """The boundary impact rule at x = boundary reached with velocity v from disengagement.

    Returns (new velocity, new mode, outcome, kind, F_max)."""
    excitation = load + error * omega * omega * math.cos(omega * t)
    u = _segment_coordinate((t - t_start) / period, seg_a, seg_b)
    k_contact = _cheb(coef, seg, 0, length[seg, 0], u) * _contact_weight(coef, length, seg, u)
    f_max = abs(v) * math.sqrt(max(k_contact, 0.0) * 3.0 / (3.0 + 2.0 * hysteresis))
    if boundary > 0:
        contact, kind = SURFACE, SURFACE_BOUNDARY
        rebound = f_max > excitation
    else:
        contact, kind = BACK, BACK_BOUNDARY
        rebound = (f_max < -excitation) if boundary_rule == 1 else (f_max > -excitation)
    # below this rebound speed the flight height v^2 / (2 |F_d|) is lost in the rounding of x = D,
    # so a chattering sequence could not resolve its flights: it ends in contact
    floor = math.sqrt(2.0 * abs(excitation) * ROUNDING_ULPS * EPSILON * max(1.0, abs(boundary)))
    if rebound and restitution * abs(v) > max(chatter_velocity, floor):
        return -restitution * v, DISENGAGED, REBOUND, kind, f_max
    if rebound:
        return 0.0, contact, STICK, kind, f_max
    return restitution * v, contact, ENTER, kind, f_max


@jit_inline
def _jacobian(t, mode, t_start, period, seg_a, seg_b, coef, length, seg, model, xi, damp_free):
    """(kx, kv) = (dF/dx, dF/dv) of x'' = -F in ``mode`` at t: J = [[0, 1], [-kx, -kv]]."""
    u = _segment_coordinate((t - t_start) / period, seg_a, seg_b)
    kbar = _cheb(coef, seg, 0, length[seg, 0], u)
    if model == IMPACT_FREE:
        return (0.0 if mode == DISENGAGED else kbar), xi
    if mode == DISENGAGED:
        return 0.0, (xi if damp_free else 0.0)
    s = _contact_weight(coef, length, seg, u)
    return kbar * s, xi * s


@jit_inline
def _tangent_rkf45(h, kx, kv, px, pv):
    """The RKF45 fifth-order step of d/dt (px, pv) = (pv, -kx_i px - kv_i pv) with the
    Jacobians kx, kv at the six stage times t + (0, C2, ..., C6) h."""
    k1x = pv
    k1v = -kx[0] * px - kv[0] * pv
    x2, v2 = _y2(px, h, k1x), _y2(pv, h, k1v)
    k2x = v2
    k2v = -kx[1] * x2 - kv[1] * v2
    x3, v3 = _y3(px, h, k1x, k2x), _y3(pv, h, k1v, k2v)
    k3x = v3
    k3v = -kx[2] * x3 - kv[2] * v3
    x4, v4 = _y4(px, h, k1x, k2x, k3x), _y4(pv, h, k1v, k2v, k3v)
    k4x = v4
    k4v = -kx[3] * x4 - kv[3] * v4
    x5, v5 = _y5(px, h, k1x, k2x, k3x, k4x), _y5(pv, h, k1v, k2v, k3v, k4v)
    k5x = v5
    k5v = -kx[4] * x5 - kv[4] * v5
    x6, v6 = _y6(px, h, k1x, k2x, k3x, k4x, k5x), _y6(pv, h, k1v, k2v, k3v, k4v, k5v)
    k6x = v6
    k6v = -kx[5] * x6 - kv[5] * v6
    return _y_new(px, h, k1x, k3x, k4x, k5x, k6x), _y_new(pv, h, k1v, k3v, k4v, k5v, k6v)


@jit_inline
def _tangent_rk4(h, kx0, kv0, kx1, kv1, kx2, kv2, px, pv):
    """One classical RK4 step of the tangent with the Jacobians at t, t + h/2, t + h."""
    k1x = pv
    k1v = -kx0 * px - kv0 * pv
    x2, v2 = px + 0.5 * h * k1x, pv + 0.5 * h * k1v
    k2x = v2
    k2v = -kx1 * x2 - kv1 * v2
    x3, v3 = px + 0.5 * h * k2x, pv + 0.5 * h * k2v
    k3x = v3
    k3v = -kx1 * x3 - kv1 * v3
    x4, v4 = px + h * k3x, pv + h * k3v
    k4x = v4
    k4v = -kx2 * x4 - kv2 * v4
    return px + h * (k1x + 2.0 * k2x + 2.0 * k3x + k4x) / 6.0, pv + h * (k1v + 2.0 * k2v + 2.0 * k3v + k4v) / 6.0


@jit
def _time_events(breaks, pulses):
    """The sorted phases in [0, 1] where a step must end: the table segment boundaries and
    the start and end of every switching pulse."""
    ev = np.empty(breaks.size + 2 * pulses.shape[0])
    n_ev = 0
    for i in range(breaks.size):
        ev[n_ev] = breaks[i]
        n_ev += 1
    for j in range(pulses.shape[0]):
        ev[n_ev] = pulses[j, 0]
        ev[n_ev + 1] = min(1.0, pulses[j, 0] + pulses[j, 1])
        n_ev += 2
    return np.unique(ev[:n_ev])


@jit_inline
def _saltation(p11, p21, p12, p22, r, c):
    """The tangent matrix after a state event: S P with the saltation matrix
    S = [[r, 0], [c, r]], r the velocity factor of the event and c = (a+ - r a-) / v-
    (Mueller 1995)."""
    return r * p11, c * p11 + r * p21, r * p12, c * p12 + r * p22


@jit_inline
def _qr(p11, p21, p12, p22, r11, singular):
    """P = Q R at a period end, Gram-Schmidt on the first column and R22 = det / R11 (exact
    in 2-D): (ln R11, ln |R22| (-inf when a stick made P singular: after it the columns are
    parallel up to round-off), Q) with R11 = ``r11`` = |first column| > 0."""
    det = p11 * p22 - p12 * p21
    q1x, q1y = p11 / r11, p21 / r11
    log_r22 = math.log(abs(det) / r11) if det != 0.0 and not singular else -math.inf
    sgn = 1.0 if det >= 0.0 else -1.0
    return math.log(r11), log_r22, q1x, q1y, -sgn * q1y, sgn * q1x


@jit_inline
def _write_samples(t, t_new, x, v, x1, v1, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                   model, load, xi, backlash, samples_per_period, next_sample, n_samples,
                   out_t, out_y, out_mode, out_force):
    """The samples of the period that fall in the step [t, t_new] from (x, v) to (x1, v1),
    on its cubic Hermite interpolant, with the pair forces there; returns the counts
    (samples written, next sample of the period)."""
    while next_sample < samples_per_period:
        ts = t_start + next_sample * period / samples_per_period
        if ts > t_new:
            break
        if ts >= t:
            xs, vs = x1, v1
            if t_new > t:
                xs, vs = _hermite(x, v, x1, v1, t_new - t, (ts - t) / (t_new - t))
            f0, f1 = _pair_forces(ts, xs, vs, mode, t_start, period, seg_a, seg_b, coef, length,
                                  seg, pulses, active, model, load, xi, backlash)
            out_t[n_samples] = ts
            out_y[n_samples, 0] = xs
            out_y[n_samples, 1] = vs
            out_mode[n_samples] = mode
            out_force[n_samples, 0] = f0
            out_force[n_samples, 1] = f1
            n_samples += 1
        next_sample += 1
    return n_samples, next_sample


@jit
def integrate(model, load, omega, xi, error, backlash, restitution, hysteresis, boundary_rule,
              damp_free, breaks, coef, length, pulses, x0, v0, mode0, periods, transient, samples_per_period,
              rtol, atol, max_steps, chatter_velocity, fixed_steps, restart, tangent,
              out_t, out_y, out_mode, out_force, poincare, poincare_mode, log, counts, events, growth, sums):
    """Integrate ``periods`` mesh periods from (x0, v0, mode0) at tau = 0.

    Samples (``samples_per_period`` per period, after ``transient`` periods) go to out_t,
    out_y (n, 2), out_mode, out_force (n, 2); the state at every period start to
    poincare (periods + 1, 2) and poincare_mode; impacts to log (rows: tau, kind, v_in,
    force, outcome) while it has room; counters to counts, and the state events of the
    sampled periods (rebounds, entries, sticks, kinks, exits from contact, grazing) to
    events. ``restart``: every sampled period restarts at tau = 0 with a fresh step (as
    ``advance`` period by period). ``tangent``: over the sampled periods also the tangent
    matrix (variational equations, saltation matrices at the state events, QR at every
    period end: growth (periods - transient, 2) receives ln R11, ln |R22|; sums the
    integral of trace J and the sum of ln |r|). Returns (status, samples, sampled
    periods completed).
    """
    period = 2.0 * math.pi / omega
    n_seg = breaks.size - 1
    ev = _time_events(breaks, pulses)
    active = np.zeros(pulses.shape[0], dtype=np.bool_)
    kx = np.empty(6)
    kv = np.empty(6)
    stage = np.array([0.0, C2, C3, C4, C5, C6])
    # the fifth-order weights (the quadrature of trace J on a step)
    weight = np.array([B1, 0.0, B3, B4, B5, B6])
    # tangent matrix [[p11, p12], [p21, p22]] (columns: the two tangent vectors)
    p11, p21, p12, p22 = 1.0, 0.0, 0.0, 1.0
    singular = False            # a stick (det S = 0) in the current period
    done = 0

    x, v, mode = x0, v0, mode0
    h = period / (fixed_steps if fixed_steps > 0 else FIRST_STEPS)
    h_min = H_MIN * period
    n_samples = 0
    n_log = 0
    run = 0
    stalls = 0
    poincare[0, 0] = x
    poincare[0, 1] = v
    poincare_mode[0] = mode
    status = OK
    for k in range(periods):
        sampled = k >= transient
        if sampled and restart:
            t_start = 0.0
            h = period / (fixed_steps if fixed_steps > 0 else FIRST_STEPS)
        else:
            t_start = k * period
        next_sample = 0
        for j in range(ev.size - 1):
            ta = t_start + ev[j] * period
            tb = t_start + ev[j + 1] * period
            if tb - ta <= 1e-15 * period:
                continue
            mid = 0.5 * (ev[j] + ev[j + 1])
            seg = 0
            while seg < n_seg - 1 and mid >= breaks[seg + 1]:
                seg += 1
            seg_a, seg_b = breaks[seg], breaks[seg + 1]
            for p in range(pulses.shape[0]):
                active[p] = pulses[p, 0] <= mid <= pulses[p, 0] + pulses[p, 1]
                if active[p] and abs(pulses[p, 0] - ev[j]) < 1e-15:
                    if n_log < log.shape[0]:
                        log[n_log, 0] = ta
                        log[n_log, 1] = pulses[p, 4]
                        log[n_log, 2] = v
                        log[n_log, 3] = load * pulses[p, 2]
                        log[n_log, 4] = PULSE_DISENGAGED if mode == DISENGAGED else PULSE_IN_CONTACT
                    n_log += 1
            t = ta
            a0 = _accel(t, x, v, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                        model, load, omega, xi, error, backlash, damp_free)
            counts[C_EVALS] += 1
            while t < tb:
                if counts[C_STEPS] + counts[C_REJECTED] >= max_steps:
                    status = MAX_STEPS
                    break
                hs = h
                truncated = t + hs >= tb - 1e-12 * period
                if truncated:
                    hs = tb - t
                if fixed_steps > 0:
                    x1, v1 = _rk4(t, x, v, a0, hs, mode, t_start, period, seg_a, seg_b, coef, length, seg,
                                  pulses, active, model, load, omega, xi, error, backlash, damp_free)
                    counts[C_EVALS] += 3
                    err = 0.0
                else:
                    x1, v1, ex, evv = _rkf45(t, x, v, a0, hs, mode, t_start, period, seg_a, seg_b, coef, length,
                                             seg, pulses, active, model, load, omega, xi, error, backlash, damp_free)
                    counts[C_EVALS] += 5
                    err = max(abs(ex) / (atol + rtol * max(abs(x1), abs(x))),
                              abs(evv) / (atol + rtol * max(abs(v1), abs(v))))
                if not (err == err) or abs(x1) > DIVERGED_X:
                    status = DIVERGED
                    break
                if err > 1.0:
                    counts[C_REJECTED] += 1
                    h = hs * max(SHRINK_MIN, SAFETY * err ** ORDER_EXPONENT)
                    if h < h_min:
                        status = STEP_UNDERFLOW
                        break
                    continue
                a1 = _accel(t + hs, x1, v1, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                            model, load, omega, xi, error, backlash, damp_free)
                counts[C_EVALS] += 1
                theta = -1.0
                reach = 0.5 * hs * (abs(v) + abs(v1))
                if min(abs(x - backlash), abs(x + backlash), abs(x1 - backlash), abs(x1 + backlash)) <= reach \
                        or _outside(x1, mode, backlash) != 0:
                    theta = _first_exit(x, v, x1, v1, hs, mode, backlash, PROBES)
                t_new = t + hs
                boundary = backlash
                if theta > 0.0:
                    # re-integrate to the event, then polish the crossing with Newton steps
                    side = _outside(_hermite(x, v, x1, v1, hs, theta)[0], mode, backlash)
                    if mode == BACK or (mode == DISENGAGED and side < 0):
                        boundary = -backlash
                    dt = theta * hs
                    xe, ve = _rk4(t, x, v, a0, dt, mode, t_start, period, seg_a, seg_b, coef, length, seg,
                                  pulses, active, model, load, omega, xi, error, backlash, damp_free)
                    counts[C_EVALS] += 3
                    t_new, ve = _polish_crossing(t + dt, xe, ve, boundary, mode, t_start, period, seg_a, seg_b,
                                                 coef, length, seg, pulses, active, model, load, omega, xi,
                                                 error, backlash, damp_free, counts)
                    t_new = min(max(t_new, t), tb)
                    x1, v1 = boundary, ve
                    a1 = _accel(t_new, x1, v1, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses,
                                active, model, load, omega, xi, error, backlash, damp_free)
                    counts[C_EVALS] += 1
                # the tangent over [t, t_new] (in the old mode)
                if tangent and sampled and t_new > t:
                    dtt = t_new - t
                    if theta > 0.0 or fixed_steps > 0:
                        kx0, kv0 = _jacobian(t, mode, t_start, period, seg_a, seg_b, coef, length, seg, model,
                                             xi, damp_free)
                        kx1, kv1 = _jacobian(t + 0.5 * dtt, mode, t_start, period, seg_a, seg_b, coef, length,
                                             seg, model, xi, damp_free)
                        kx2, kv2 = _jacobian(t + dtt, mode, t_start, period, seg_a, seg_b, coef, length, seg,
                                             model, xi, damp_free)
                        p11, p21 = _tangent_rk4(dtt, kx0, kv0, kx1, kv1, kx2, kv2, p11, p21)
                        p12, p22 = _tangent_rk4(dtt, kx0, kv0, kx1, kv1, kx2, kv2, p12, p22)
                        sums[S_TRACE] -= dtt * (kv0 + 4.0 * kv1 + kv2) / 6.0
                    else:
                        quad = 0.0
                        for i in range(6):
                            kx[i], kv[i] = _jacobian(t + stage[i] * dtt, mode, t_start, period, seg_a, seg_b,
                                                     coef, length, seg, model, xi, damp_free)
                            quad += weight[i] * kv[i]
                        p11, p21 = _tangent_rkf45(dtt, kx, kv, p11, p21)
                        p12, p22 = _tangent_rkf45(dtt, kx, kv, p12, p22)
                        sums[S_TRACE] -= dtt * quad
                    if not (abs(p11) + abs(p21) + abs(p12) + abs(p22) < DIVERGED_TANGENT):
                        status = DIVERGED
                        break
                if sampled:
                    n_samples, next_sample = _write_samples(
                        t, t_new, x, v, x1, v1, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses,
                        active, model, load, xi, backlash, samples_per_period, next_sample, n_samples,
                        out_t, out_y, out_mode, out_force)
                counts[C_STEPS] += 1
                if t_new - t <= 1e-15 * period:
                    stalls += 1
                    if stalls > STALLS:
                        status = STEP_UNDERFLOW
                        break
                else:
                    stalls = 0
                t = t_new
                x, v, a0 = x1, v1, a1
                if theta > 0.0:
                    v_minus, a_minus = v, a0
                    if model == IMPACT_FREE or mode != DISENGAGED:
                        # a kink of f(x), or leaving contact: no state reset
                        what = E_KINKS if model == IMPACT_FREE else E_LEAVES
                        r = 1.0
                        if mode == DISENGAGED:
                            mode = SURFACE if boundary > 0 else BACK
                        else:
                            mode = DISENGAGED
                    else:
                        v_in = v
                        v, mode, outcome, kind, f_max = _boundary_impact(
                            t, v, boundary, t_start, period, seg_a, seg_b, coef, length, seg, load, omega, error,
                            restitution, hysteresis, boundary_rule, chatter_velocity)
                        if outcome == REBOUND:
                            what, r = E_REBOUNDS, -restitution
                        elif outcome == ENTER:
                            what, r = E_ENTRIES, restitution
                        else:
                            what, r = E_STICKS, 0.0
                        run += 1
                        counts[C_MAX_RUN] = max(counts[C_MAX_RUN], run)
                        if outcome == STICK:
                            counts[C_STICKS] += 1
                        if outcome != REBOUND:
                            run = 0
                        if n_log < log.shape[0]:
                            log[n_log, 0] = t
                            log[n_log, 1] = kind
                            log[n_log, 2] = v_in
                            log[n_log, 3] = f_max
                            log[n_log, 4] = outcome
                        n_log += 1
                    a0 = _accel(t, x, v, mode, t_start, period, seg_a, seg_b, coef, length, seg, pulses, active,
                                model, load, omega, xi, error, backlash, damp_free)
                    counts[C_EVALS] += 1
                    if sampled:
                        events[what] += 1
                        if v_minus == 0.0:
                            events[E_GRAZING] += 1
                        elif tangent:
                            p11, p21, p12, p22 = _saltation(p11, p21, p12, p22, r, (a0 - r * a_minus) / v_minus)
                            if r != 0.0:
                                sums[S_LOG_RESET] += math.log(abs(r))
                            else:
                                sums[S_LOG_RESET] = -math.inf
                                singular = True
                elif fixed_steps > 0:
                    h = period / fixed_steps
                elif not truncated:
                    h = hs * min(GROW_MAX, SAFETY * max(err, ERROR_FLOOR) ** ORDER_EXPONENT)
            if status != OK:
                break
            t = tb
        if status != OK:
            break
        poincare[k + 1, 0] = x
        poincare[k + 1, 1] = v
        poincare_mode[k + 1] = mode
        if tangent and sampled:
            r11 = math.hypot(p11, p21)
            if not (r11 > 0.0 and r11 < math.inf):
                status = DIVERGED
                break
            growth[done, 0], growth[done, 1], p11, p21, p12, p22 = _qr(p11, p21, p12, p22, r11, singular)
            singular = False
            done += 1
    counts[C_LOG] = n_log
    return status, n_samples, done


@jit
def advance(model, load, omega, xi, error, backlash, restitution, hysteresis, boundary_rule,
            damp_free, breaks, coef, length, pulses, states, modes, periods, rtol, atol, max_steps,
            chatter_velocity, status):
    """Advance each state (x, v) of ``states`` (m, 2) with contact mode ``modes`` by
    ``periods`` mesh periods in place (everything in the models is periodic with the mesh
    period, so a state at a period start may restart at tau = 0); per-state status."""
    out_t = np.empty(0)
    out_y = np.empty((0, 2))
    out_mode = np.empty(0, dtype=np.int64)
    out_force = np.empty((0, 2))
    poincare = np.empty((periods + 1, 2))
    poincare_mode = np.empty(periods + 1, dtype=np.int64)
    log = np.empty((0, 5))
    counts = np.zeros(6, dtype=np.int64)
    events = np.zeros(N_EVENTS, dtype=np.int64)
    growth = np.empty((0, 2))
    sums = np.zeros(2)
    for i in range(states.shape[0]):
        counts[:] = 0
        st, _, _ = integrate(model, load, omega, xi, error, backlash, restitution, hysteresis, boundary_rule,
                             damp_free, breaks, coef, length, pulses, states[i, 0], states[i, 1], modes[i], periods,
                             periods, 1, rtol, atol, max_steps, chatter_velocity, 0, False, False,
                             out_t, out_y, out_mode, out_force, poincare, poincare_mode, log, counts, events,
                             growth, sums)
        states[i, 0] = poincare[periods, 0]
        states[i, 1] = poincare[periods, 1]
        modes[i] = poincare_mode[periods]
        status[i] = st
