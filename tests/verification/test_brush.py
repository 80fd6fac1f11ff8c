"""The brush model against the analytic brush model (Pacejka 2012, sec. 3.2:
parabolic pressure, elastic bristles, constant friction), the limits of its
viscoelastic bristles, its friction law and its texture contact."""

from __future__ import annotations

import numpy as np
import pytest

from tirelab.brush import Brush
from tirelab.tire import BrushSpec, FrictionLawSpec

A, B, FZ, MU, K = 0.05, 0.03, 2000.0, 1.2, 3.0e7  # half length, half width, N, -, N/m^3
C_P = K * 2 * B  # tread stiffness per unit length of the patch, N/m^2


def spec(bristles=200, mu_s=MU, mu_c=MU, k2=0.0, eta=0.0, k1=K, **extra) -> BrushSpec:
    ve = {"k1": f"{k1} N/m^3", "k2": f"{k2} N/m^3", "eta": f"{eta} N*s/m^3"}
    law = {"mu_static": mu_s, "mu_coulomb": mu_c, "v_stribeck": "2 m/s"}
    return BrushSpec.model_validate({"source": "test brush", "bristles": bristles, "longitudinal": ve, "lateral": ve,
                                     "friction_x": law, "friction_y": law, **extra})


def analytic(sigma):
    """Pacejka (3.25)-(3.27): F = 3 mu Fz s (1 - |s| + s^2/3), s = theta sigma,
    theta = 2 c_p a^2 / (3 mu Fz); M = mu Fz a s (1 - 3|s| + 3 s^2 - |s|^3);
    full sliding beyond |s| = 1. Returns the magnitudes (signs are applied by the caller)."""
    s = np.minimum(np.abs(2 * C_P * A**2 / (3 * MU * FZ) * np.asarray(sigma)), 1.0)
    return 3 * MU * FZ * s * (1 - s + s**2 / 3), MU * FZ * A * s * (1 - 3 * s + 3 * s**2 - s**3)


def steady(brush, **inputs):
    return brush.steady(fz=FZ, vx=20.0, a=A, b=B, **inputs)


@pytest.mark.parametrize("bristles", [100, 400])
def test_side_slip_matches_the_analytic_brush(bristles, record):
    """Fy(alpha) and Mz(alpha) over the whole range to full sliding. The
    bristles are point loads at the centres of 2a/N cells: the sums are
    midpoint rules of the analytic integrals, error O(1/N^2) (measured 6e-5
    at N = 100, 4e-6 at N = 400); limits 2e-4 (N = 100) and 2e-5 (N = 400) of
    mu Fz (and mu Fz a)."""
    brush = Brush(spec(bristles))
    alphas = np.radians([0.1, 0.5, 1, 2, 3, 4, 6, 10, 20, 30, 38, 45])  # to full sliding (38.7 deg)
    fy = np.array([steady(brush, alpha=a)["Fy"] for a in alphas])
    mz = np.array([steady(brush, alpha=a)["Mz"] for a in alphas])
    fy_ref, mz_ref = analytic(np.tan(alphas))
    err_f = np.max(np.abs(-fy - fy_ref)) / (MU * FZ)
    err_m = np.max(np.abs(mz - mz_ref)) / (MU * FZ * A)
    limit = 2e-4 if bristles == 100 else 2e-5
    record(f"brush Fy(alpha) vs analytic brush, {bristles} bristles", err_f, limit, "muFz")
    record(f"brush Mz(alpha) vs analytic brush, {bristles} bristles", err_m, limit, "muFza")


def test_small_slip_stiffness_trail_and_saturation(record):
    """Cornering stiffness 2 c_p a^2 at small slip: a midpoint sum of a linear
    deflection, exact to round-off (limit 1e-12); trail a/3: the centroid of
    the midpoint loads, off by 1/N^2 = 6.25e-6 for N = 400 (limit 1e-5);
    |Fy| = mu Fz and Mz = 0 at full sliding (theta sigma > 1, every bristle
    slides: exact to round-off)."""
    brush = Brush(spec(400))
    a = np.radians(0.01)
    small = steady(brush, alpha=a)
    stiffness = -small["Fy"] / np.tan(a)
    trail = small["Mz"] / -small["Fy"]
    record("brush cornering stiffness = 2 c_p a^2", abs(stiffness / (2 * C_P * A**2) - 1), 1e-12, "rel")
    record("brush pneumatic trail = a/3 at small slip", abs(trail / (A / 3) - 1), 1e-5, "rel")
    full = steady(brush, alpha=np.radians(50))
    record("brush full sliding |Fy| = mu Fz", abs(-full["Fy"] / (MU * FZ) - 1), 1e-12, "rel")
    record("brush full sliding Mz -> 0", abs(full["Mz"]) / (MU * FZ * A), 1e-12, "muFza")


def test_longitudinal_slip_matches_the_analytic_brush(record):
    """Fx(kappa) with the practical slip sigma_x = kappa / (1 + kappa): the
    bristle travels 2a at the rolling speed vx (1 + kappa). Limit 2e-5 of mu
    Fz (400 bristles, as for side slip)."""
    brush = Brush(spec(400))
    kappas = np.array([-0.1, -0.03, -0.01, 0.002, 0.01, 0.05, 0.2])
    fx = np.array([steady(brush, kappa=k)["Fx"] for k in kappas])
    ref = analytic(kappas / (1 + kappas))[0] * np.sign(kappas)
    record("brush Fx(kappa) vs analytic brush, 400 bristles", np.max(np.abs(fx - ref)) / (MU * FZ), 2e-5, "muFz")


def test_viscoelastic_limits(record):
    """A standard linear solid is k1 at low frequency and k1 + k2 at high: with
    the relaxation time far below the passage time 2a/V (2.5 ms) the cornering
    stiffness is 2 (k1 2b) a^2, far above it 2 ((k1 + k2) 2b) a^2. Limit 2e-3:
    tau / passage = 1e-3 and 1e3 leave about 1e-3 of the other regime."""
    passage = 2 * A / 20.0
    a = np.radians(0.01)
    for tau, k_eff, name in ((1e-3 * passage, K, "relaxed"), (1e3 * passage, 2 * K, "glassy")):
        brush = Brush(spec(400, k2=K, eta=K * tau))
        out = steady(brush, alpha=a)
        stiffness = -out["Fy"] / np.tan(a)
        record(f"brush viscoelastic {name} limit, stiffness", abs(stiffness / (2 * k_eff * 2 * B * A**2) - 1), 2e-3, "rel")
        assert out["hysteresis_power"] >= 0


def test_sliding_speed_friction_law(record):
    """At full sliding a tip slides at |Vs + D(delta)/Dt|, the slip speed
    vx tan(alpha) plus the rate at which its deflection changes along the
    patch. With bristles 1000 times stiffer than the tread of the other tests
    that rate is 1e-3 of |Vs|, so Fy / Fz = mu(|Vs|) = mu_c + (mu_s - mu_c) /
    (1 + |Vs/v_str|^2.5) to about 1e-3 (the limit)."""
    brush = Brush(spec(200, mu_s=1.5, mu_c=1.0, k1=1000 * K))
    worst = 0.0
    for alpha_deg in (20, 40):
        vs = 20.0 * np.tan(np.radians(alpha_deg))
        mu = 1.0 + 0.5 / (1 + (vs / 2.0) ** 2.5)
        out = steady(brush, alpha=np.radians(alpha_deg))
        worst = max(worst, abs(-out["Fy"] / FZ / mu - 1))
    record("brush mu(v) law at full sliding", worst, 1e-3, "rel")


def test_combined_slip_stays_inside_the_friction_ellipse(record):
    """Each bristle's force stays inside its friction ellipse (mu_x q, mu_y q),
    so their sum stays inside (mu_x Fz, mu_y Fz) (a sum of points in scaled
    copies of a convex set): exact to round-off."""
    law_x = FrictionLawSpec.model_validate({"mu_static": 1.4, "mu_coulomb": 1.4, "v_stribeck": "2 m/s"})
    brush = Brush(spec(200, mu_s=1.3, mu_c=1.3).model_copy(update={"friction_x": law_x}))
    worst = 0.0
    for k in (-0.3, -0.05, 0.02, 0.1):
        for a in np.radians([1, 3, 8, 20]):
            out = steady(brush, kappa=k, alpha=a)
            worst = max(worst, (out["Fx"] / (1.4 * FZ)) ** 2 + (out["Fy"] / (1.3 * FZ)) ** 2)
    record("brush combined slip (Fx/mux Fz)^2 + (Fy/muy Fz)^2, max", worst, 1.0 + 1e-12, "")


def test_long_steps_equal_fine_steps(record):
    """The two-passage integration of a long step equals stepping through it
    in short steps, for held inputs (it skips only repeated steady passages)."""
    fine = Brush(spec(100)).run(fz=FZ, vx=20.0, a=A, b=B, alpha=np.full(100, 0.03), kappa=0.02, dt=1e-3)
    coarse = Brush(spec(100)).run(fz=FZ, vx=20.0, a=A, b=B, alpha=np.full(1, 0.03), kappa=0.02, dt=0.1)
    mean_fine = fine.mean()
    err = max(abs(coarse.iloc[0][c] - mean_fine[c]) / (MU * FZ) for c in ("Fx", "Fy"))
    record("brush long step (two passages) vs 100 short steps", err, 1e-3, "muFz")


def test_wheel_in_the_air_releases_the_tread():
    out = Brush(spec(100)).run(fz=[FZ, 0.0, -5.0], vx=20.0, a=A, b=B, alpha=0.05, dt=1e-3)
    assert np.all(out.iloc[1:][["Fx", "Fy", "Mz", "friction_power"]].to_numpy() == 0.0)


def texture_brush(mpd_mm, k_vertical=8e8, rows=4, bristles=200):
    return Brush(spec(bristles, rows=rows,
                      vertical={"k1": f"{k_vertical} N/m^3", "k2": f"{k_vertical} N/m^3", "eta": "1e5 N*s/m^3"},
                      texture={"source": "generated", "mean_profile_depth": f"{mpd_mm} mm", "wavelength": "10 mm"}))


def contact_area(brush, vx=60 / 3.6, fz=4000.0):
    out = brush.run(fz=np.full(40, fz), vx=vx, a=0.06, b=0.04, dt=2e-3)
    return out["contact_area"].iloc[10:].mean()


def test_texture_lowers_the_real_contact_area(record):
    """At Fz = 4 kN and 60 km/h (the source's case): a larger mean profile
    depth, or a stiffer tread, leaves fewer bristles touching the road; a
    smooth road gives the nominal area (every bristle loaded). Strict
    monotonicity is asserted; the areas are in docs/validation.md."""
    nominal = 2 * 0.06 * 2 * 0.04
    areas = [contact_area(texture_brush(m)) for m in (0.3, 0.6, 1.2)]
    stiff = contact_area(texture_brush(0.6, k_vertical=3.2e9))
    assert areas[0] < nominal and areas[0] > areas[1] > areas[2] > 0
    assert stiff < areas[1]
    record("texture: area(MPD 1.2 mm) / area(MPD 0.3 mm) (< 1)", areas[2] / areas[0], 1.0, "")


def test_slip_power_is_all_dissipated(record):
    """Energy: in the steady state the power the road does against the slip,
    -(Fx Vsx + Fy Vsy) with Vsx = -kappa vx, Vsy = vx tan(alpha), is all
    dissipated: sliding at the tips plus the tread losses (dashpots and the
    elastic energy the bristles carry out of the patch). The update is exact
    in energy per substep, but its work uses the force at mid-substep where
    -F.Vs uses the reported end-of-substep force: they differ by O(1/N),
    about 1 % at N = 200 and 0.24 % at N = 800 (measured, about 2/N). Viscoelastic
    bristles, Stribeck friction, combined slip; limit 5e-3 at N = 800 (4/N)."""
    brush = Brush(spec(800, k2=K, eta=K * 1e-3, mu_s=1.4, mu_c=1.0))
    worst = 0.0
    for k, a in ((0.0, 0.02), (0.03, 0.05), (-0.1, 0.1), (0.05, 0.0)):
        out = steady(brush, kappa=k, alpha=a)
        work = -(out["Fx"] * (-k * 20.0) + out["Fy"] * 20.0 * np.tan(a))
        worst = max(worst, abs(out["friction_power"] + out["hysteresis_power"] - work) / work)
    record("brush: sliding + tread losses = slip power (800 bristles)", worst, 5e-3, "rel")


def test_contact_area_falls_with_speed(record):
    """The tread's storage stiffness rises with the excitation frequency
    2 pi V / wavelength (standard linear solid), so it fills less of the
    texture at speed: over the same 8 m of road, the area at 130 km/h is below
    that at 10 km/h (the source's 'contact area against speed')."""
    nominal = 2 * 0.06 * 2 * 0.04

    def area(v_kmh):
        v = v_kmh / 3.6
        out = texture_brush(0.8).run(fz=np.full(80, 4000.0), vx=v, a=0.06, b=0.04, dt=8.0 / v / 80)
        return out["contact_area"].iloc[10:].mean() / nominal

    slow, fast = area(10), area(130)
    record("texture: area(130 km/h) / area(10 km/h) (< 1)", fast / slow, 1.0, "")
