"""An independent solution of the laser experiment, for its verification:
the same linear problem (a laminate of layers, each of constant properties,
anisotropic in the plane; convection h to the ambient on both faces; the
far edges of the square 0..L adiabatic; a Gaussian or top-hat flux on the
outer face, on from t_on to t_off) solved by

- a double cosine series in the plane (exact for the adiabatic edges and
  the planes of symmetry): mode (m, n) has the lateral term
  (k_x a_m^2 + k_y b_n^2) T, a_m = m pi / L, b_n = n pi / L;
- thermal quadrupoles through the thickness in the Laplace domain (Maillet,
  Andre, Batsale, Degiovanni, Moyne, "Thermal quadrupoles", 2000): each
  layer a 2 x 2 transfer matrix of (temperature, flux), with
  gamma^2 = (rho c p + k_x a^2 + k_y b^2) / k_z;
- the fixed-Talbot inversion of the Laplace transform (Abate and Valko,
  "Multi-precision Laplace transform inversion", 2004), of the step
  response; the laser's switching off is the step's delayed negative.

Nothing of it is shared with the finite-volume model it checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import j1


@dataclass(frozen=True)
class Slab:
    thickness: float
    conductivity: float
    heat_capacity: float
    #: In-plane over through: along x, along y.
    ratio_x: float = 1.0
    ratio_y: float = 1.0


def talbot_nodes(t: np.ndarray, terms: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """The fixed Talbot contour's nodes s and weights w, (times, terms):
    f(t) = Re sum w exp(s t) F(s)."""
    t = np.asarray(t, float)
    theta = np.arange(1, terms) * math.pi / terms
    cot = 1.0 / np.tan(theta)
    r = 2.0 * terms / (5.0 * t)
    s = np.concatenate([r[:, None], r[:, None] * (theta * cot + 1j * theta)[None, :]], axis=1)
    sigma = theta + (theta * cot - 1.0) * cot
    w = (r / terms)[:, None] * np.concatenate([[0.5 + 0j], 1.0 + 1j * sigma])[None, :]
    return s, w


def talbot(transform, t: np.ndarray, terms: int = 24) -> np.ndarray:
    """f(t) from its Laplace transform F (a function of an array of complex s)."""
    s, w = talbot_nodes(t, terms)
    return np.real(np.sum(w * np.exp(np.asarray(t, float)[:, None] * s) * transform(s), axis=-1))


def _log_cosh(x):
    """log cosh x for complex x of positive real part, without overflow."""
    return x + np.log1p(np.exp(-2.0 * x)) - math.log(2.0)


def face_transforms(slabs: list[Slab], lateral: np.ndarray, s: np.ndarray, h_out: float, h_in: float):
    """The Laplace transforms of the outer and inner face temperatures per
    unit flux transform on the outer face, for each lateral eigenvalue
    (k_x a^2 + k_y b^2 per slab: an array (slabs, modes)) and each s."""
    # per slab the matrix over its cosh: [[1, t/(k g)], [k g t, 1]], t = tanh(g e)
    a = np.ones((len(lateral[0]), *s.shape), complex)
    b = np.zeros_like(a)
    c = np.zeros_like(a)
    d = np.ones_like(a)
    log_scale = np.zeros_like(a)
    for i, slab in enumerate(slabs):
        g = np.sqrt((slab.heat_capacity * s[None] + lateral[i][:, None, None]) / slab.conductivity)
        x = g * slab.thickness
        th = np.tanh(x)
        kg = slab.conductivity * g
        m11, m12, m21, m22 = 1.0, th / kg, kg * th, 1.0
        a, b, c, d = a * m11 + b * m21, a * m12 + b * m22, c * m11 + d * m21, c * m12 + d * m22
        log_scale = log_scale + _log_cosh(x)
    # bottom: flux out = h_in theta_o; top: theta_i = Z phi_i, phi_i = q - h_out theta_i
    top = a + b * h_in  # theta_i over theta_o (over the cosh product)
    z = top / (c + d * h_in)
    outer = z / (1.0 + h_out * z)
    inner = outer / top * np.exp(-log_scale)
    return outer, inner


def flux_modes(profile: str, power: float, radius: float, half_width: float, modes: int):
    """The cosine-series coefficients of the absorbed flux over the quarter
    0..L squared: q(x, y) = sum eps_m eps_n / L^2 Q_mn cos(a_m x) cos(b_n y),
    Q_mn = the integral of q cos cos over the quarter."""
    m = np.arange(modes)
    a = m * math.pi / half_width
    A, B = np.meshgrid(a, a, indexing="ij")
    rho = np.hypot(A, B)
    if profile == "gaussian":
        # 2 P / (pi w^2) exp(-2 r^2 / w^2): its integral over the quarter is P / 4
        q = power / 4.0 * np.exp(-(rho**2) * radius**2 / 8.0)
    else:
        # P / (pi a^2) within r < a: the quarter of the disc's transform 2 pi a J1(a rho) / rho
        with np.errstate(invalid="ignore", divide="ignore"):
            q = np.where(rho > 0, power / (math.pi * radius**2) * 0.25 * 2 * math.pi * radius * j1(radius * rho)
                         / np.where(rho > 0, rho, 1.0), power / 4.0)
    eps = np.where(m == 0, 1.0, 2.0)
    return A, B, q * np.outer(eps, eps) / half_width**2


def solve(slabs: list[Slab], profile: str, power: float, radius: float, half_width: float, h_out: float,
          h_in: float, on: float, off: float, times, outer_points, inner_points, modes: int = 60,
          terms: int = 20) -> tuple[np.ndarray, np.ndarray]:
    """The outer and inner face temperature rises at the points ((n, 2), m), (times, points) each, K."""
    A, B, q = flux_modes(profile, power, radius, half_width, modes)
    # the modes within the circle of the largest one (a square's corners add nothing a circle's modes do not)
    keep = (np.abs(q) > np.abs(q).max() * 1e-13) & (np.hypot(A, B) <= A.max())
    a, b, q = A[keep], B[keep], q[keep]
    lateral = np.array([s.conductivity * (s.ratio_x * a**2 + s.ratio_y * b**2) for s in slabs])

    def step(t):
        t = np.asarray(t, float)
        out = [np.zeros((len(t), len(outer_points))), np.zeros((len(t), len(inner_points)))]
        live = t > 0
        if not live.any():
            return out
        tt = t[live]
        s, w = talbot_nodes(tt, terms)
        kernel = (w * np.exp(tt[:, None] * s) / s)[None]  # the step: q / s
        mode_o = np.empty((len(a), len(tt)))
        mode_i = np.empty_like(mode_o)
        for chunk in range(0, len(a), 1000):  # (modes, times, terms) arrays of a bounded size
            part = slice(chunk, chunk + 1000)
            fo, fi = face_transforms(slabs, lateral[:, part], s, h_out, h_in)
            mode_o[part] = np.real(np.sum(fo * kernel, axis=-1))
            mode_i[part] = np.real(np.sum(fi * kernel, axis=-1))
        for j, (pts, mode) in enumerate(((outer_points, mode_o), (inner_points, mode_i))):
            pts = np.asarray(pts, float)
            shape = np.cos(np.outer(np.abs(pts[:, 0]), a)) * np.cos(np.outer(np.abs(pts[:, 1]), b)) * q  # (points, modes)
            out[j][live] = mode.T @ shape.T
        return out

    t = np.asarray(times, float)
    up_o, up_i = step(t - on)
    down_o, down_i = step(t - off)
    return up_o - down_o, up_i - down_i
