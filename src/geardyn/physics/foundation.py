"""Fillet-foundation compliance of a tooth, alone and coupled to its neighbour (paper 2.3).

Self term (Sainsot, Velex & Duverger 2004, ASME J. Mech. Des. 126(4) 748-752): the
deflection along the load line of a tooth loaded by a unit force, caused by the
elasticity of the gear body under its root,

    1/k_f = cos^2(a1) / (E B) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2 a1)],
    X*(h_f, theta_f) = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F,

with S_f = 2 r_f theta_f the root thickness (arc; theta_f where the fillet meets the
root circle, :class:`~geardyn.physics.gear.ToothGeometry`), h_f = r_f / r_int, and u_f
the distance from the root circle to the point where the load line crosses the tooth
centre line. The fit is
stated for 1.4 <= h_f <= 7 and 0.01 <= theta_f <= 0.12; outside it a ``GeardynWarning``
is emitted.

Coupling of adjacent teeth (the paper's "improved" foundation; its coefficients are not
printed). The gear body is the annulus r_int <= r <= r_f (plane strain, shear modulus
mu = E / (2 (1 + nu)), face width B), clamped at the bore and loaded on the root circle
by the tooth roots. Each root carries, per unit contact force, the tangential force
T = cos a1, the normal force N = sin a1 (towards the centre) and the moment M = T u_f,
spread over its root width S_f (uniform shear, uniform pressure, linear pressure). The
annulus is solved exactly by Fourier series in theta (Michell's solution, Barber,
Elasticity, 3rd ed. 2010, ch. 8-9), and the root of tooth i, ``offset`` root pitches
2 pi / z ahead of tooth j along its tangential load, moves by the work-conjugate
averages over its own root width (u_t, v, phi) = K (T, N, M) (:func:`root_influence`),
so that tooth i deflects along its own load line by

    lambda_ij = [cos a1_i, sin a1_i, cos a1_i u_f,i] K [cos a1_j, sin a1_j, cos a1_j u_f,j]^T

(m/N), symmetric (Maxwell-Betti) by construction. Its mode n = 0 is the torsion of the
body, T (h_f^2 - 1) / (4 pi mu B), which moves every tooth equally; in a thick body the
differences of K between two distances are those of the Flamant half plane (both tested).
Where the rim depth r_f - r_int is below 1.2 tooth heights (the rim thickness limit of
AGMA 2001-D04 / ISO 6336-3), the teeth stiffen the ring they stand on, which the annulus
leaves out, and a ``GeardynWarning`` says so. See docs/model.md 4.4.
"""

from __future__ import annotations

import functools
import math
import warnings

import numpy as np

from geardyn.physics.errors import GeardynWarning
from geardyn.physics.gear import Gear, GearPair
from geardyn.physics.tooth_compliance import ToothCompliance

#: Sainsot et al. (2004), Table 1: rows L*, M*, P*, Q*; columns A..F.
SAINSOT_COEFFICIENTS = {
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}

#: Stated validity of the Sainsot fit: h_f and theta_f (rad).
SAINSOT_RANGE = {"h_f": (1.4, 7.0), "theta_f": (0.01, 0.12)}


def sainsot_coefficient(name: str, h_f: float, theta_f: float) -> float:
    """X*(h_f, theta_f) of Sainsot et al. (2004) for X in L, M, P, Q (dimensionless)."""
    a, b, c, d, e, f = SAINSOT_COEFFICIENTS[name]
    return a / theta_f**2 + b * h_f**2 + c * h_f / theta_f + d / theta_f + e * h_f + f


def foundation_parameters(pair: GearPair, gear: Gear) -> tuple[float, float, float]:
    """(h_f, theta_f, S_f) of ``gear``: h_f = r_f / r_int, theta_f (rad) and
    S_f = 2 r_f theta_f (m); warns when (h_f, theta_f) lie outside the Sainsot fit."""
    tooth = pair.tooth(gear)
    r_f, theta_f = tooth.root_radius, tooth.fillet_root_angle
    h_f = r_f / gear.bore_radius
    for label, value, lo, hi in outside_sainsot_range(h_f, theta_f):
        warnings.warn(
            f"{gear.name}: Sainsot fillet-foundation fit used outside its range "
            f"({label} = {value:.4g}, stated range {lo}-{hi})", GeardynWarning, stacklevel=3)
    return h_f, theta_f, 2.0 * r_f * theta_f


def outside_sainsot_range(h_f: float, theta_f: float) -> list[tuple[str, float, float, float]]:
    """(name, value, low, high) of each of h_f and theta_f (rad) outside
    :data:`SAINSOT_RANGE`, where the fit is extrapolated (empty inside it)."""
    return [(label, value, *SAINSOT_RANGE[label]) for label, value in (("h_f", h_f), ("theta_f", theta_f))
            if not SAINSOT_RANGE[label][0] <= value <= SAINSOT_RANGE[label][1]]


def sainsot_fit(pair: GearPair) -> dict[str, dict]:
    """Where each gear of ``pair`` ("pinion", "gear") lies on the Sainsot fit: its ``h_f``
    = r_f / r_int, ``theta_f`` (rad), whether both are ``inside`` the fit's range, and the
    ``outside`` entries of :func:`outside_sainsot_range`."""
    fits = {}
    for name, gear in (("pinion", pair.pinion), ("gear", pair.gear)):
        h_f, theta_f = pair.tooth(gear).root_radius / gear.bore_radius, pair.tooth(gear).fillet_root_angle
        outside = outside_sainsot_range(h_f, theta_f)
        fits[name] = {"h_f": h_f, "theta_f": theta_f, "inside": not outside, "outside": outside}
    return fits


def load_line_height(pair: GearPair, gear: Gear, tc: ToothCompliance) -> np.ndarray:
    """u_f (m): distance from the root circle to where the load line crosses the centre line."""
    return tc.load_height - tc.load_half_thickness * np.tan(tc.load_angle) - pair.tooth(gear).root_radius


def foundation_self(pair: GearPair, gear: Gear, tc: ToothCompliance, width: float) -> np.ndarray:
    """Sainsot self compliance 1/k_f (m/N) at each contact point of ``tc``."""
    h_f, theta_f, s_f = foundation_parameters(pair, gear)
    l_, m_, p_, q_ = (sainsot_coefficient(n, h_f, theta_f) for n in "LMPQ")
    ratio = load_line_height(pair, gear, tc) / s_f
    a1 = tc.load_angle
    return np.cos(a1) ** 2 / (gear.youngs_modulus * width) * (
        l_ * ratio**2 + m_ * ratio + p_ * (1.0 + q_ * np.tan(a1) ** 2))


# --------------------------------------------------------------------------- gear body

#: Backup ratio (rim depth / tooth height) below which the rim bends under the teeth
#: (AGMA 2001-D04, rim thickness factor K_B = 1 for a backup ratio of 1.2 and more; the
#: rim thickness factor Y_B of ISO 6336-3 has the same limit): below it the teeth stiffen
#: the ring they stand on, which an annulus bounded by the root circle leaves out.
RIM_BACKUP_RATIO = 1.2

#: Fourier modes per radian of the root half angle theta_f. Past n ~ 1/theta_f the terms
#: of every series fall like n^-3 (two sinc factors of the distributed load and of the
#: averaging, one 1/n of the surface compliance), so N = MODES_PER_RADIAN / theta_f
#: modes leave a relative truncation error below 1e-6 (tested by doubling N).
MODES_PER_RADIAN = 2000.0


def _compressibility(nu: float) -> float:
    """d = mu / (lambda + 2 mu) = (1 - 2 nu) / (2 (1 - nu)) in plane strain (dimensionless;
    0 for an incompressible body, where lambda / mu is infinite but lambda d = 1 - 2 d)."""
    return (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))


def _boundary_rows(n, powers, coef_u, coef_v, dilatational, at_bore, at_root, d):
    """Rows of the boundary system of mode n for Michell fields (u_r, u_theta) =
    (U cos n theta, V sin n theta), U = coef_u f(rho), V = coef_v f(rho), f a power rho^m
    scaled to ``at_bore`` at the bore and ``at_root`` at the root circle: u_r and u_theta
    at the bore, sigma_rr / mu and sigma_rtheta / mu at the root circle (rho = 1), with
    sigma_rr = lambda e + 2 mu U' and sigma_rtheta = mu (V' - V/rho - n U/rho). The
    ``dilatational`` fields are normalised to the dilatation e = d f(rho)/rho (so that
    lambda e / mu = (1 - 2 d) f(rho)/rho stays finite as nu -> 1/2); the others are
    gradients of harmonic potentials (e = 0). Returns the (..., 4, k) matrix and the
    (..., 2, k) root displacements."""
    u_root, v_root = coef_u * at_root, coef_v * at_root
    s_root = (1.0 - 2.0 * d) * dilatational * at_root + 2.0 * powers * u_root
    r_root = -n * u_root + (powers - 1.0) * v_root
    matrix = np.stack([coef_u * at_bore, coef_v * at_bore, s_root, r_root], axis=-2)
    return matrix, np.stack([u_root, v_root], axis=-2)


def _higher_mode_system(n: np.ndarray, h_f: float, nu: float):
    """Boundary system of the modes n >= 2 (arrays over n): the fields with non-zero
    dilatation, rho^(n+1) and rho^(1-n), and the gradients of the harmonic potentials
    rho^(+-n) cos n theta, i.e. rho^(n-1) (1, -1) and rho^(-n-1) (1, 1) times -n
    (Barber, Elasticity, 3rd ed. 2010, ch. 8-9, here in displacements). The decaying
    fields are scaled by h_f^m so that each is of order one at its own boundary."""
    d = _compressibility(nu)
    n = n[:, None]
    powers = np.hstack([n + 1.0, n - 1.0, 1.0 - n, -1.0 - n])
    coef_u = np.hstack([((n + 2) * d - n) / (4 * (n + 1)), n, ((2 - n) * d + n) / (4 * (1 - n)), -n])
    coef_v = np.hstack([((n + 2) - n * d) / (4 * (n + 1)), -n, (-(2 - n) - n * d) / (4 * (1 - n)), -n])
    growing = np.array([True, True, False, False])
    at_bore = h_f ** np.where(growing, -powers, 0.0)
    at_root = h_f ** np.where(growing, 0.0, powers)
    return _boundary_rows(n, powers, coef_u, coef_v, np.array([1.0, 0.0, 1.0, 0.0]), at_bore, at_root, d)


def _first_mode_system(h_f: float, nu: float):
    """Boundary system of mode n = 1: rho^2 with dilatation, the rigid translation (1, -1),
    (h_f rho)^-2 (1, 1) and, in place of rho^0 with dilatation (which coincides with the
    translation), the logarithmic field U = A ln(h_f rho), V = (d - 1)/2 - A ln(h_f rho),
    A = (1 + d)/2, which carries the net force (sigma_rr = mu (2 - d) / rho,
    sigma_rtheta = -mu d / rho)."""
    d = _compressibility(nu)
    matrix, root = _boundary_rows(1.0, np.array([2.0, 0.0, -2.0]), np.array([(3 * d - 1) / 8, 1.0, -1.0]),
                                  np.array([(3 - d) / 8, -1.0, -1.0]), np.array([1.0, 0.0, 0.0]),
                                  np.array([h_f**-2, 1.0, 1.0]), np.array([1.0, 1.0, h_f**-2]), d)
    log_root = (1.0 + d) / 2.0 * math.log(h_f)
    matrix = np.insert(matrix, 2, [0.0, (d - 1) / 2, 2 - d, -d], axis=1)
    root = np.insert(root, 2, [log_root, (d - 1) / 2 - log_root], axis=1)
    return matrix[None], root[None]


def _disc_mode_compliance(n: np.ndarray, nu: float) -> np.ndarray:
    """G_n (len(n), 2, 2) of mode n >= 2 where the bore no longer reaches the root circle
    (h_f^-(n-1) below double precision): the growing fields alone, i.e. the solid disc,

        G_n = [[n - d, n d - 1], [n d - 1, n - d]] / (2 (n^2 - 1) (1 - d)),

    which tends to the half plane's (1 - nu) / n on the diagonal."""
    d = _compressibility(nu)
    scale = 1.0 / (2.0 * (n**2 - 1.0) * (1.0 - d))
    diagonal, off = (n - d) * scale, (n * d - 1.0) * scale
    return np.stack([np.stack([diagonal, off], -1), np.stack([off, diagonal], -1)], -2)


def annulus_surface_compliance(h_f: float, nu: float, modes: int) -> np.ndarray:
    """G_n (modes + 1, 2, 2), dimensionless: the root-circle displacements of the annulus
    1 <= r / r_int <= h_f, clamped at the bore (u = 0), under the root-circle tractions
    sigma_rr = p cos n theta, sigma_rtheta = q sin n theta (plane strain, shear modulus mu):
    (u_r, u_theta) = (r_f / mu) G_n (p, q) (cos n theta, sin n theta). For n = 0 the
    diagonal holds the uniform radial load and the torsion,

        u_r = p r_f d (h_f^2 - 1) / (2 mu ((1 - d) h_f^2 + d)),   u_theta = q r_f (h_f^2 - 1) / (2 mu)

    (d = (1 - 2 nu) / (2 (1 - nu)); the latter under a uniform shear q; G_0 has no
    off-diagonal terms). Modes up to the one where h_f^-(n-1) < 1e-17 are solved in full,
    the others are the solid disc's (:func:`_disc_mode_compliance`). G_n is symmetric
    (reciprocity), which the cross compliance relies on."""
    d = _compressibility(nu)
    g = np.zeros((modes + 1, 2, 2))
    g[0, 0, 0] = d * (h_f**2 - 1.0) / (2.0 * ((1.0 - d) * h_f**2 + d))
    g[0, 1, 1] = (h_f**2 - 1.0) / 2.0
    full = min(modes, 2 + math.ceil(17.0 * math.log(10.0) / math.log(h_f)))
    rhs = np.zeros((4, 2))
    rhs[2, 0] = rhs[3, 1] = 1.0
    for index, (matrix, root) in ((slice(1, 2), _first_mode_system(h_f, nu)),
                                  (slice(2, full + 1), _higher_mode_system(np.arange(2.0, full + 1), h_f, nu))):
        g[index] = root @ np.linalg.solve(matrix, np.broadcast_to(rhs, matrix.shape[:-2] + (4, 2)))
    g[full + 1:] = _disc_mode_compliance(np.arange(full + 1.0, modes + 1), nu)
    return g


def _load_weights(theta_f: float, modes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fourier weights of the root loads over the root width |theta| <= theta_f:
    eps_n (1/2 for n = 0, else 1), s_n = sin(n theta_f) / (n theta_f) (the uniform load and
    the average over a root width) and the first moment
    b_n = (1/pi) int theta sin(n theta) dtheta = (2/pi) [sin(n theta_f)/n^2 - theta_f cos(n theta_f)/n]."""
    n = np.arange(modes + 1.0)
    eps = np.where(n == 0, 0.5, 1.0)
    s = np.sinc(n * theta_f / np.pi)
    nn = np.where(n == 0, 1.0, n)
    b = np.where(n == 0, 0.0, (2 / np.pi) * (np.sin(nn * theta_f) / nn**2 - theta_f * np.cos(nn * theta_f) / nn))
    return eps, s, b


def root_influence(h_f: float, nu: float, theta_f: float, angle: float, modes: int | None = None) -> np.ndarray:
    """Dimensionless 3 x 3 influence matrix K of the gear body, an annulus clamped at the
    bore (h_f = r_f / r_int, Poisson ratio nu, plane strain), between two tooth roots of
    half angle theta_f whose centres are ``angle`` (rad) apart, the observed root ahead
    of the loaded one along its tangential load.

    Loads on the loaded root, spread over its root width S_f = 2 r_f theta_f: the
    tangential force T as a uniform shear T / (B S_f), the normal force N (towards the
    centre) as a uniform pressure N / (B S_f), the moment M (the tooth leaning along T)
    as the linear pressure 12 M x / (B S_f^3) (x along T from the root centre). Observed,
    the work-conjugate averages over the observed root width: u_t = mean u_theta,
    v = -mean u_r, phi = (12 / S_f^3) int x (-u_r) dx. Then

        (u_t, v, r_f phi) = K (T, N, M / r_f) / (mu B)      (mu = E / (2 (1 + nu))),

    with Fourier series over the modes n of the annulus (``annulus_surface_compliance``),
    e.g. K_tT = (1/pi) sum eps_n s_n^2 G22_n cos(n angle), whose n = 0 term is the torsion
    (h_f^2 - 1) / (4 pi). K(angle)^T = K(-angle) (Maxwell-Betti). ``modes`` defaults to
    MODES_PER_RADIAN / theta_f."""
    modes = int(math.ceil(MODES_PER_RADIAN / theta_f)) if modes is None else modes
    g = annulus_surface_compliance(h_f, nu, modes)
    eps, s, b = _load_weights(theta_f, modes)
    n = np.arange(modes + 1.0)
    cos, sin = np.cos(n * angle), np.sin(n * angle)
    g11, g12, g22 = g[:, 0, 0], g[:, 0, 1], g[:, 1, 1]
    uniform = eps * s**2 / math.pi                  # uniform load, averaged
    mixed = 1.5 / theta_f**3 * s * b                # linear pressure against an average
    linear = 9.0 * math.pi / (4.0 * theta_f**6) * b**2
    return np.array([
        [np.sum(uniform * g22 * cos), -np.sum(uniform * g12 * sin), np.sum(mixed * g12 * cos)],
        [np.sum(uniform * g12 * sin), np.sum(uniform * g11 * cos), np.sum(mixed * g11 * sin)],
        [np.sum(mixed * g12 * cos), -np.sum(mixed * g11 * sin), np.sum(linear * g11 * cos)],
    ])


@functools.lru_cache(maxsize=64)
def _cached_influence(h_f: float, nu: float, theta_f: float, angle: float) -> np.ndarray:
    """root_influence with its default number of modes, read-only and cached (the mesh
    stiffness evaluates the same two roots for every phase and zone)."""
    k = root_influence(h_f, nu, theta_f, angle)
    k.flags.writeable = False
    return k


def _warn_thin_rim(pair: GearPair, gear: Gear) -> None:
    """GeardynWarning where the rim depth r_f - r_int is below RIM_BACKUP_RATIO tooth heights."""
    rim = pair.tooth(gear).root_radius - gear.bore_radius
    height = (gear.addendum_factor + gear.dedendum_factor) * pair.module
    if rim < RIM_BACKUP_RATIO * height:
        warnings.warn(
            f"{gear.name}: rim depth {rim * 1e3:.3g} mm is less than {RIM_BACKUP_RATIO} tooth heights "
            f"({RIM_BACKUP_RATIO * height * 1e3:.3g} mm); the teeth stiffen such a thin rim, which the "
            "annulus model of the gear body leaves out", GeardynWarning, stacklevel=4)


def _root_loads(angle, height, root_radius: float) -> np.ndarray:
    """(T, N, M / r_f) at the root per unit contact force at load angle ``angle`` (rad) whose
    load line crosses the centre line ``height`` (m) above the root circle, statically
    equivalent to the contact force on the annulus (docs/model.md 4.4): the moment
    M = cos a1 u_f is carried by a linear radial pressure, which on the root circle has no
    moment about the gear axis but a tangential resultant -M / r_f, so the tangential load
    is T = cos a1 (1 + u_f / r_f) (the force's whole torque r_b = cos a1 (r_f + u_f) over
    r_f); N = sin a1 (dimensionless)."""
    angle = np.asarray(angle, dtype=float)
    moment = np.cos(angle) * np.asarray(height) / root_radius
    return np.stack([np.cos(angle) + moment, np.sin(angle), moment])


def foundation_cross(pair: GearPair, gear: Gear, observed_angle: np.ndarray,
                     observed_height: np.ndarray, loaded_angle: np.ndarray,
                     loaded_height: np.ndarray, offset: float, width: float) -> np.ndarray:
    """Deflection (m/N) along the load line of an observed tooth per unit load on a loaded
    tooth whose root lies ``offset`` root pitches away from it (signed: +1 when the
    observed root lies ahead along the loaded tooth's tangential load), through the
    gear body as a clamped annulus (:func:`root_influence`). Angles are the load angles
    alpha_1 (rad), heights the load-line heights u_f (m), ``width`` the face width B (m).
    ``offset = 0`` gives the annulus self term of a tooth (for comparison with
    :func:`foundation_self`, which also holds the local fillet)."""
    _warn_thin_rim(pair, gear)
    tooth = pair.tooth(gear)
    r_f = tooth.root_radius
    k = _cached_influence(r_f / gear.bore_radius, gear.poisson, tooth.fillet_root_angle,
                          offset * 2.0 * math.pi / gear.teeth)
    shear_modulus = gear.youngs_modulus / (2.0 * (1.0 + gear.poisson))
    observed = _root_loads(observed_angle, observed_height, r_f)
    loaded = _root_loads(loaded_angle, loaded_height, r_f)
    return np.einsum("i...,ij,j...->...", observed, k, loaded) / (shear_modulus * width)


def annulus_self(pair: GearPair, gear: Gear, tc: ToothCompliance, width: float) -> np.ndarray:
    """The annulus's own self compliance (m/N) of a tooth (:func:`foundation_cross` at
    offset 0): the floor of the self foundation term beside the cross term. Sainsot's term
    (:func:`foundation_self`) holds the annulus's and the local fillet's deformation, so it
    is mostly the larger (0.92-0.99 for Table 1); outside its range (theta_f above 0.12:
    18 teeth, a Poisson ratio near 0) its extrapolation can fall below the annulus's, and
    the two-pair compliance matrix, positive definite with the annulus's own self terms
    (the annulus's flexibility), could then lose that (docs/model.md 4.4)."""
    u_f = load_line_height(pair, gear, tc)
    return foundation_cross(pair, gear, tc.load_angle, u_f, tc.load_angle, u_f, 0.0, width)
