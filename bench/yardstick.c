/* The machine yardstick of bench_dynamics.py: a plain fixed-step classical RK4 of the
 * impact-free model with square-wave stiffness,
 *
 *     x'' + xi x' + k(phase) f(x) = F + eps omega^2 cos(omega tau),
 *     f(x) = x - D (x > D), 0 (|x| <= D), x + D (x < -D),
 *
 * k = k_double for phase < f, k_single after, `steps` steps per mesh period, the period
 * split at phase f so that no step crosses the stiffness jump, and every kink x = +-D
 * located by linear interpolation inside a step and stepped to. This is the "plain C RK4
 * of the impact-free model with events" of issue 11 (20.7 ns per step on the machine the
 * issue was measured on); it sets the kernel's times per step against what this machine
 * does for the same equations in the same run.
 */
#include <math.h>

static double accel(double t, double x, double v, double k, double F, double w, double xi, double eps, double D)
{
    double fx = x > D ? x - D : (x < -D ? x + D : 0.0);
    return F + eps * w * w * cos(w * t) - xi * v - k * fx;
}

static void rk4(double t, double *x, double *v, double h, double k, double F, double w, double xi, double eps,
                double D)
{
    double k1x = *v, k1v = accel(t, *x, *v, k, F, w, xi, eps, D);
    double k2x = *v + 0.5 * h * k1v, k2v = accel(t + 0.5 * h, *x + 0.5 * h * k1x, k2x, k, F, w, xi, eps, D);
    double k3x = *v + 0.5 * h * k2v, k3v = accel(t + 0.5 * h, *x + 0.5 * h * k2x, k3x, k, F, w, xi, eps, D);
    double k4x = *v + h * k3v, k4v = accel(t + h, *x + h * k3x, k4x, k, F, w, xi, eps, D);
    *x += h * (k1x + 2.0 * k2x + 2.0 * k3x + k4x) / 6.0;
    *v += h * (k1v + 2.0 * k2v + 2.0 * k3v + k4v) / 6.0;
}

static int region(double x, double D) { return x > D ? 1 : (x < -D ? -1 : 0); }

/* Integrate `periods` mesh periods from (x, v); the last state in out[0..1]; returns the steps. */
long yardstick(double F, double w, double xi, double eps, double D, double f, double k_double, double k_single,
               long periods, long steps, double x, double v, double *out)
{
    const double period = 2.0 * M_PI / w;
    long n = 0;
    for (long p = 0; p < periods; ++p) {
        for (int zone = 0; zone < 2; ++zone) {
            double ta = p * period + (zone ? f * period : 0.0), tb = p * period + (zone ? period : f * period);
            double k = zone ? k_single : k_double;
            long m = (long)ceil(steps * (tb - ta) / period);
            double h = (tb - ta) / m, t = ta;
            for (long i = 0; i < m; ++i) {
                double x0 = x, v0 = v;
                rk4(t, &x, &v, h, k, F, w, xi, eps, D);
                ++n;
                if (region(x, D) != region(x0, D)) {     /* a kink: step to it, then on to the step's end */
                    double b = region(x0, D) + region(x, D) > 0 ? D : -D;
                    double s = (b - x0) / (x - x0) * h;
                    x = x0;
                    v = v0;
                    rk4(t, &x, &v, s, k, F, w, xi, eps, D);
                    rk4(t + s, &x, &v, h - s, k, F, w, xi, eps, D);
                    n += 2;
                }
                t = ta + (i + 1) * h;
            }
        }
    }
    out[0] = x;
    out[1] = v;
    return n;
}
