//! Magic Formula 6.1 / 6.2 tire model (Pacejka 2012, ch. 4.3.2; the MF-Tyre
//! 6.1.2 equation manual; Besselink, Schmeitz and Pacejka 2010), steady state
//! and with first-order relaxation, in the ISO-W (TYDEX W) axis system.
//!
//! Where the book and the reference implementation MFeval (Furlan Tassara)
//! differ in a detail, this follows MFeval, which the tests compare against:
//! the unstarred camber in Dt, Bt, s and Mx, the load floor FZMIN in Mz, the
//! low-speed reductions, and the iteration for Re and omega. Turn slip is not
//! modelled (phi = 0, all zeta = 1).
//!
//! Motorcycle extensions: the crown contour ellipse (`MC_CONTOUR_A/B`) places
//! the contact point and the loaded radius at large camber, and an optional
//! separate camber term in the argument of the lateral Magic Formula (Sharp,
//! Evangelou and Limebeer 2004), switched on by a non-zero `PCYG1`.

use std::f64::consts::PI;

use serde::Deserialize;

use crate::ConfigError;

const EPS: f64 = 1e-6; // Pacejka (4.E6a): keeps divisions away from zero

/// MATLAB's sign: 0 at 0.
fn sgn(x: f64) -> f64 {
    if x > 0.0 { 1.0 } else if x < 0.0 { -1.0 } else { 0.0 }
}

/// Sign that is 1 at 0 (for the epsilon guards of the book).
fn sgn1(x: f64) -> f64 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

/// The Magic Formula sine with shape C, stiffness factor B and curvature E.
#[inline]
fn magic(b: f64, c: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    (c * (bx - e * (bx - bx.atan())).atan()).sin()
}

/// The cosine form used for the weighting functions and the trail.
#[inline]
fn magic_cos(b: f64, c: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    (c * (bx - e * (bx - bx.atan())).atan()).cos()
}

macro_rules! parameters {
    ($( $name:ident = $default:expr ),* $(,)?) => {
        /// The coefficients of a `.tir` property file, SI units, named as in
        /// the file (lower case here). Missing coefficients are 0, missing
        /// scaling factors 1.
        #[derive(Debug, Clone, Deserialize)]
        #[serde(default, rename_all = "SCREAMING_SNAKE_CASE", deny_unknown_fields)]
        pub struct MfParams { $( pub $name: f64, )* }

        impl Default for MfParams {
            fn default() -> Self { Self { $( $name: $default, )* } }
        }

        /// Every coefficient name this implementation reads, as in a `.tir` file.
        pub const PARAMETER_NAMES: &[&str] = &[$( stringify!($name), )*];
    };
}

parameters! {
    fittyp = 61.0, longvl = 16.7, vxlow = 1.0,
    unloaded_radius = 0.0, width = 0.0, aspect_ratio = 0.0, rim_radius = 0.0, rim_width = 0.0,
    inflpres = 0.0, nompres = 0.0,
    fnomin = 0.0, vertical_stiffness = 0.0, mc_contour_a = 0.0, mc_contour_b = 0.0,
    breff = 0.0, dreff = 0.0, freff = 0.0, q_re0 = 1.0, q_v1 = 0.0, q_v2 = 0.0, q_fz2 = 0.0,
    q_fcx = 0.0, q_fcy = 0.0, q_cam = 0.0, pfz1 = 0.0, q_fcy2 = 0.0, q_cam1 = 0.0, q_cam2 = 0.0,
    q_cam3 = 0.0, q_fys1 = 0.0, q_fys2 = 0.0, q_fys3 = 0.0, bottom_offst = 0.0, bottom_stiff = 0.0,
    longitudinal_stiffness = 0.0, lateral_stiffness = 0.0,
    pcfx1 = 0.0, pcfx2 = 0.0, pcfx3 = 0.0, pcfy1 = 0.0, pcfy2 = 0.0, pcfy3 = 0.0,
    q_ra1 = 0.0, q_ra2 = 0.0, q_rb1 = 0.0, q_rb2 = 0.0,
    presmin = 0.0, presmax = 0.0, fzmin = 0.0, fzmax = 0.0, kpumin = -1.0, kpumax = 1.0,
    alpmin = -1.5, alpmax = 1.5, cammin = -1.5, cammax = 1.5,
    lfzo = 1.0, lcx = 1.0, lmux = 1.0, lex = 1.0, lkx = 1.0, lhx = 1.0, lvx = 1.0,
    lcy = 1.0, lmuy = 1.0, ley = 1.0, lky = 1.0, lkyc = 1.0, lkzc = 1.0, lhy = 1.0, lvy = 1.0,
    ltr = 1.0, lres = 1.0, lxal = 1.0, lyka = 1.0, lvyka = 1.0, ls = 1.0, lmx = 1.0, lvmx = 1.0,
    lmy = 1.0,
    pcx1 = 0.0, pdx1 = 0.0, pdx2 = 0.0, pdx3 = 0.0, pex1 = 0.0, pex2 = 0.0, pex3 = 0.0, pex4 = 0.0,
    pkx1 = 0.0, pkx2 = 0.0, pkx3 = 0.0, phx1 = 0.0, phx2 = 0.0, pvx1 = 0.0, pvx2 = 0.0,
    ppx1 = 0.0, ppx2 = 0.0, ppx3 = 0.0, ppx4 = 0.0,
    rbx1 = 0.0, rbx2 = 0.0, rbx3 = 0.0, rcx1 = 0.0, rex1 = 0.0, rex2 = 0.0, rhx1 = 0.0,
    qsx1 = 0.0, qsx2 = 0.0, qsx3 = 0.0, qsx4 = 0.0, qsx5 = 0.0, qsx6 = 0.0, qsx7 = 0.0,
    qsx8 = 0.0, qsx9 = 0.0, qsx10 = 0.0, qsx11 = 0.0, qsx12 = 0.0, qsx13 = 0.0, qsx14 = 0.0,
    ppmx1 = 0.0,
    pcy1 = 0.0, pdy1 = 0.0, pdy2 = 0.0, pdy3 = 0.0, pey1 = 0.0, pey2 = 0.0, pey3 = 0.0,
    pey4 = 0.0, pey5 = 0.0, pky1 = 0.0, pky2 = 0.0, pky3 = 0.0, pky4 = 2.0, pky5 = 0.0,
    pky6 = 0.0, pky7 = 0.0, phy1 = 0.0, phy2 = 0.0, pvy1 = 0.0, pvy2 = 0.0, pvy3 = 0.0,
    pvy4 = 0.0, ppy1 = 0.0, ppy2 = 0.0, ppy3 = 0.0, ppy4 = 0.0, ppy5 = 0.0,
    rby1 = 0.0, rby2 = 0.0, rby3 = 0.0, rby4 = 0.0, rcy1 = 0.0, rey1 = 0.0, rey2 = 0.0,
    rhy1 = 0.0, rhy2 = 0.0, rvy1 = 0.0, rvy2 = 0.0, rvy3 = 0.0, rvy4 = 0.0, rvy5 = 0.0,
    rvy6 = 0.0,
    pcyg1 = 0.0, peyg1 = 0.0, peyg2 = 0.0,
    qsy1 = 0.0, qsy2 = 0.0, qsy3 = 0.0, qsy4 = 0.0, qsy5 = 0.0, qsy6 = 0.0, qsy7 = 0.0,
    qsy8 = 0.0,
    qbz1 = 0.0, qbz2 = 0.0, qbz3 = 0.0, qbz4 = 0.0, qbz5 = 0.0, qbz9 = 0.0, qbz10 = 0.0,
    qcz1 = 0.0, qdz1 = 0.0, qdz2 = 0.0, qdz3 = 0.0, qdz4 = 0.0, qdz6 = 0.0, qdz7 = 0.0,
    qdz8 = 0.0, qdz9 = 0.0, qdz10 = 0.0, qdz11 = 0.0, qez1 = 0.0, qez2 = 0.0, qez3 = 0.0,
    qez4 = 0.0, qez5 = 0.0, qhz1 = 0.0, qhz2 = 0.0, qhz3 = 0.0, qhz4 = 0.0,
    ssz1 = 0.0, ssz2 = 0.0, ssz3 = 0.0, ssz4 = 0.0, ppz1 = 0.0, ppz2 = 0.0,
}

/// How an evaluation treats its inputs, as MFeval's use mode.
#[derive(Debug, Clone, Copy)]
pub struct Mode {
    /// Clamp inputs to the ranges of the file and apply the low-speed
    /// reductions (MF-Tyre's limit checks).
    pub limits: bool,
    /// alpha* = tan(alpha) sgn(Vx), gamma* = sin(gamma) (Pacejka 4.E3-4).
    pub alpha_star: bool,
}

impl Default for Mode {
    fn default() -> Self { Self { limits: true, alpha_star: true } }
}

/// One operating point. `pressure` <= 0 means INFLPRES, `omega` = 0 means
/// "free rolling at this slip" (solved for, with the effective radius).
#[derive(Debug, Clone, Copy, Default)]
pub struct MfInput {
    pub fz: f64,
    pub kappa: f64,
    pub alpha: f64,
    pub gamma: f64,
    pub vx: f64,
    pub pressure: f64,
    pub omega: f64,
}

/// Bits of `MfOutput::clamped`: which inputs were outside the file's ranges.
pub mod limit {
    pub const FZ: u32 = 1;
    pub const KAPPA: u32 = 2;
    pub const ALPHA: u32 = 4;
    pub const GAMMA: u32 = 8;
    pub const PRESSURE: u32 = 16;
    pub const LOW_SPEED: u32 = 32;
    pub const NAMES: [&str; 6] = ["Fz", "kappa", "alpha", "gamma", "pressure", "low speed"];
}

/// Forces, moments and the extras of MFeval, SI, ISO-W.
#[derive(Debug, Clone, Copy, Default)]
pub struct MfOutput {
    pub fx: f64,
    pub fy: f64,
    pub fz: f64,
    pub mx: f64,
    pub my: f64,
    pub mz: f64,
    /// Effective rolling radius, deflection, loaded radius.
    pub re: f64,
    pub rho: f64,
    pub rl: f64,
    pub omega: f64,
    /// Contact patch half length and half width.
    pub a: f64,
    pub b: f64,
    /// Pneumatic trail and residual torque.
    pub trail: f64,
    pub mzr: f64,
    pub mux: f64,
    pub muy: f64,
    /// Carcass stiffnesses (longitudinal, lateral, vertical).
    pub cx: f64,
    pub cy: f64,
    pub cz: f64,
    /// Slip stiffnesses dFy/dalpha (negative in ISO-W) and dFx/dkappa.
    pub kya: f64,
    pub kxk: f64,
    /// Relaxation lengths.
    pub sigma_x: f64,
    pub sigma_y: f64,
    /// Lateral position of the contact point from the wheel plane (crown contour).
    pub contact_y: f64,
    pub clamped: u32,
}

impl MfOutput {
    pub const NAMES: [&'static str; 24] = [
        "Fx", "Fy", "Fz", "Mx", "My", "Mz", "Re", "rho", "Rl", "omega", "a", "b", "trail", "Mzr", "mux", "muy",
        "Cx", "Cy", "Cz", "Kya", "Kxk", "sigma_x", "sigma_y", "contact_y",
    ];

    pub fn as_array(&self) -> [f64; 24] {
        [
            self.fx, self.fy, self.fz, self.mx, self.my, self.mz, self.re, self.rho, self.rl, self.omega, self.a,
            self.b, self.trail, self.mzr, self.mux, self.muy, self.cx, self.cy, self.cz, self.kya, self.kxk,
            self.sigma_x, self.sigma_y, self.contact_y,
        ]
    }
}

/// Inputs after the limit checks, with what the equations need of them.
struct Point {
    fz: f64,
    /// Fz with the FZMIN floor (aligning moment, loaded radius).
    fz_floor: f64,
    fz_user: f64,
    kappa: f64,
    kappa_user: f64,
    gamma: f64,
    vx: f64,
    p: f64,
    dfz: f64,
    dpi: f64,
    alpha_s: f64,
    gamma_s: f64,
    cos_alpha_prime: f64,
    /// 1 above VXLOW; the smooth low-speed reduction below.
    smooth: f64,
}

/// Pure-slip lateral quantities reused by the combined forces and Mz.
struct Lateral {
    fy0: f64,
    muy: f64,
    kya: f64,
    shy: f64,
    svy: f64,
    by: f64,
    cy: f64,
}

#[derive(Debug, Clone)]
pub struct MagicFormula {
    p: MfParams,
    q_fz1: f64,
    fz0_prime: f64,
}

impl MagicFormula {
    pub fn new(p: MfParams) -> Result<Self, ConfigError> {
        let fit = p.fittyp as i64;
        if fit != 61 && fit != 62 {
            return Err(ConfigError::new(
                "MODEL.FITTYP",
                &format!("{fit} is not supported: tirelab implements MF 6.1 (61) and 6.2 (62)"),
            ));
        }
        let positive = [
            ("DIMENSION.UNLOADED_RADIUS", p.unloaded_radius),
            ("DIMENSION.WIDTH", p.width),
            ("VERTICAL.FNOMIN", p.fnomin),
            ("VERTICAL.VERTICAL_STIFFNESS", p.vertical_stiffness),
            ("OPERATING_CONDITIONS.NOMPRES", p.nompres),
            ("OPERATING_CONDITIONS.INFLPRES", p.inflpres),
            ("MODEL.LONGVL", p.longvl),
            ("MODEL.VXLOW", p.vxlow),
            ("SCALING_COEFFICIENTS.LFZO", p.lfzo),
            ("LONGITUDINAL_COEFFICIENTS.PCX1", p.pcx1),
            ("LATERAL_COEFFICIENTS.PCY1", p.pcy1),
            ("STRUCTURAL.LONGITUDINAL_STIFFNESS", p.longitudinal_stiffness),
            ("STRUCTURAL.LATERAL_STIFFNESS", p.lateral_stiffness),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ConfigError::new(key, "must be finite and positive"));
            }
        }
        let ranges = [
            ("VERTICAL_FORCE_RANGE.FZMIN/FZMAX", p.fzmin, p.fzmax),
            ("LONG_SLIP_RANGE.KPUMIN/KPUMAX", p.kpumin, p.kpumax),
            ("SLIP_ANGLE_RANGE.ALPMIN/ALPMAX", p.alpmin, p.alpmax),
            ("INCLINATION_ANGLE_RANGE.CAMMIN/CAMMAX", p.cammin, p.cammax),
            ("INFLATION_PRESSURE_RANGE.PRESMIN/PRESMAX", p.presmin, p.presmax),
        ];
        for (key, lo, hi) in ranges {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(ConfigError::new(key, "the minimum must be below the maximum"));
            }
        }
        let disc = (p.vertical_stiffness * p.unloaded_radius / p.fnomin).powi(2) - 4.0 * p.q_fz2;
        if disc < 0.0 {
            return Err(ConfigError::new("VERTICAL.Q_FZ2", "too large for VERTICAL_STIFFNESS: no linear load term is left"));
        }
        if p.mc_contour_a < 0.0 || p.mc_contour_b < 0.0 || ((p.mc_contour_a > 0.0) != (p.mc_contour_b > 0.0)) {
            return Err(ConfigError::new("VERTICAL.MC_CONTOUR_A/B", "both zero (car tire) or both positive"));
        }
        let fz0_prime = p.lfzo * p.fnomin;
        Ok(Self { q_fz1: disc.sqrt(), fz0_prime, p })
    }

    pub fn params(&self) -> &MfParams {
        &self.p
    }

    /// The parameters with some scaling factors changed (grip from the
    /// thermal state, for instance).
    pub fn params_mut(&mut self) -> &mut MfParams {
        &mut self.p
    }

    fn point(&self, u: &MfInput, mode: Mode, clamped: &mut u32) -> Point {
        let p = &self.p;
        let fz_user = u.fz.max(0.0);
        let mut fz = fz_user;
        let (mut kappa, mut alpha, mut gamma) = (u.kappa, u.alpha, u.gamma);
        let mut pressure = if u.pressure > 0.0 { u.pressure } else { p.inflpres };
        let vx = u.vx;
        let mut smooth = 1.0;
        let mut fz_floor = fz;
        if mode.limits {
            if vx.abs() <= p.vxlow {
                *clamped |= limit::LOW_SPEED;
                smooth = 1.0 - 0.5 * (1.0 + (PI * vx / p.vxlow).cos());
                kappa *= (vx / p.vxlow).abs();
            }
            let speed_sum = vx.abs() + (alpha.tan() * vx).abs();
            if speed_sum < p.vxlow {
                alpha *= speed_sum / p.vxlow;
            }
            let clamp = |x: &mut f64, lo: f64, hi: f64, bit: u32| -> u32 {
                if *x < lo || *x > hi {
                    *x = x.clamp(lo, hi);
                    bit
                } else {
                    0
                }
            };
            *clamped |= clamp(&mut alpha, p.alpmin, p.alpmax, limit::ALPHA)
                | clamp(&mut gamma, p.cammin, p.cammax, limit::GAMMA)
                | clamp(&mut pressure, p.presmin, p.presmax, limit::PRESSURE)
                | clamp(&mut kappa, p.kpumin, p.kpumax, limit::KAPPA);
            if fz > p.fzmax || (fz > 0.0 && fz < p.fzmin) {
                *clamped |= limit::FZ;
            }
            fz = fz.min(p.fzmax);
            fz_floor = fz.max(p.fzmin);
        }
        let (alpha_s, gamma_s) =
            if mode.alpha_star { (alpha.tan() * sgn(vx), gamma.sin()) } else { (alpha, gamma) };
        let vsy = alpha.tan() * vx.abs();
        let vc = (vx * vx + vsy * vsy).sqrt();
        let cos_alpha_prime = vx / (vc + EPS * sgn1(vc));
        Point {
            fz,
            fz_floor,
            fz_user,
            kappa,
            kappa_user: u.kappa,
            gamma,
            vx,
            p: pressure,
            dfz: (fz - self.fz0_prime) / self.fz0_prime,
            dpi: (pressure - p.nompres) / p.nompres,
            alpha_s,
            gamma_s,
            cos_alpha_prime,
            smooth,
        }
    }

    /// Pure longitudinal slip: Fx0, mu_x and the slip stiffness (4.E9-E18).
    fn fx0(&self, x: &Point, mode: Mode) -> (f64, f64, f64) {
        let p = &self.p;
        let (dfz, dpi) = (x.dfz, x.dpi);
        let cx = p.pcx1 * p.lcx;
        let mux = if x.fz == 0.0 {
            0.0
        } else {
            (p.pdx1 + p.pdx2 * dfz) * (1.0 + p.ppx3 * dpi + p.ppx4 * dpi * dpi) * (1.0 - p.pdx3 * x.gamma * x.gamma) * p.lmux
        };
        let dx = mux * x.fz;
        let kxk = x.fz * (p.pkx1 + p.pkx2 * dfz) * (p.pkx3 * dfz).exp() * (1.0 + p.ppx1 * dpi + p.ppx2 * dpi * dpi) * p.lkx;
        let bx = kxk / (cx * dx + EPS * sgn1(dx));
        let shx = (p.phx1 + p.phx2 * dfz) * p.lhx * x.smooth;
        let svx = x.fz * (p.pvx1 + p.pvx2 * dfz) * p.lvx * p.lmux * x.smooth;
        let kx = x.kappa + shx;
        let mut ex = (p.pex1 + p.pex2 * dfz + p.pex3 * dfz * dfz) * (1.0 - p.pex4 * sgn(kx)) * p.lex;
        if mode.limits {
            ex = ex.min(1.0);
        }
        let mut fx0 = dx * magic(bx, cx, ex, kx) + svx;
        if x.vx < 0.0 {
            fx0 = -fx0;
        }
        (fx0, mux, kxk)
    }

    /// Pure side slip (4.E19-E30), at the camber `gamma_s` given.
    fn fy0(&self, x: &Point, gamma_s: f64, mode: Mode) -> Lateral {
        let p = &self.p;
        let (dfz, dpi, fz) = (x.dfz, x.dpi, x.fz);
        let f0 = self.fz0_prime;
        let kya = p.pky1 * f0 * (1.0 + p.ppy1 * dpi) * (1.0 - p.pky3 * gamma_s.abs())
            * (p.pky4 * ((fz / f0) / ((p.pky2 + p.pky5 * gamma_s * gamma_s) * (1.0 + p.ppy2 * dpi))).atan()).sin()
            * p.lky;
        let kyg0 = fz * (p.pky6 + p.pky7 * dfz) * (1.0 + p.ppy5 * dpi) * p.lkyc;
        let muy = if fz == 0.0 {
            0.0
        } else {
            (p.pdy1 + p.pdy2 * dfz) * (1.0 + p.ppy3 * dpi + p.ppy4 * dpi * dpi) * (1.0 - p.pdy3 * gamma_s * gamma_s) * p.lmuy
        };
        let dy = muy * fz;
        let cy = p.pcy1 * p.lcy;
        let by = kya / (cy * dy + EPS * sgn1(dy));
        let shy_load = (p.phy1 + p.phy2 * dfz) * p.lhy;
        let svy_load = fz * (p.pvy1 + p.pvy2 * dfz) * p.lvy * p.lmuy;
        let (shy, svy, fy0) = if p.pcyg1 != 0.0 {
            // Motorcycle form: camber enters through its own Magic Formula term
            // whose slope at zero is the camber stiffness Kyg0.
            let cg = p.pcyg1;
            let bg = kyg0 / (cg * dy + EPS * sgn1(dy));
            let eg = (p.peyg1 + p.peyg2 * dfz).min(1.0);
            let shy = shy_load * x.smooth;
            let svy = svy_load * x.smooth;
            let ay = x.alpha_s + shy;
            let ey = self.ey(dfz, 0.0, ay, mode);
            let bga = bg * gamma_s;
            let arg = cy * (by * ay - ey * (by * ay - (by * ay).atan())).atan() + cg * (bga - eg * (bga - bga.atan())).atan();
            (shy, svy, dy * arg.sin() + svy)
        } else {
            let svyg = fz * (p.pvy3 + p.pvy4 * dfz) * gamma_s * p.lkyc * p.lmuy;
            let shy = (shy_load + (kyg0 * gamma_s - svyg) / (kya + EPS * sgn1(kya))) * x.smooth;
            let svy = (svy_load + svyg) * x.smooth;
            let ay = x.alpha_s + shy;
            let ey = self.ey(dfz, gamma_s, ay, mode);
            (shy, svy, dy * magic(by, cy, ey, ay) + svy)
        };
        let fy0 = if mode.alpha_star && x.vx < 0.0 { -fy0 } else { fy0 };
        Lateral { fy0, muy, kya, shy, svy, by, cy }
    }

    fn ey(&self, dfz: f64, gamma_s: f64, ay: f64, mode: Mode) -> f64 {
        let p = &self.p;
        let ey = (p.pey1 + p.pey2 * dfz) * (1.0 + p.pey5 * gamma_s * gamma_s - (p.pey3 + p.pey4 * gamma_s) * sgn1(ay)) * p.ley;
        if mode.limits { ey.min(1.0) } else { ey }
    }

    /// Weighting of Fy by longitudinal slip, and the kappa-induced side force (4.E58-E67).
    fn gyk(&self, x: &Point, mode: Mode) -> f64 {
        let p = &self.p;
        let mut eyk = p.rey1 + p.rey2 * x.dfz;
        if mode.limits {
            eyk = eyk.min(1.0);
        }
        let byk = (p.rby1 + p.rby4 * x.gamma_s * x.gamma_s) * (p.rby2 * (x.alpha_s - p.rby3)).atan().cos() * p.lyka;
        let shyk = p.rhy1 + p.rhy2 * x.dfz;
        magic_cos(byk, p.rcy1, eyk, x.kappa + shyk) / magic_cos(byk, p.rcy1, eyk, shyk)
    }

    /// Effective rolling radius and wheel speed: for a given omega, or solved
    /// with the slip (kappa Vx + Vx = Re omega) when omega is 0.
    fn rolling(&self, x: &Point, omega_in: f64) -> (f64, f64, f64) {
        let p = &self.p;
        let (r0, v0) = (p.unloaded_radius, p.longvl);
        let cz = p.vertical_stiffness * (1.0 + p.pfz1 * x.dpi);
        let fzr = x.fz_user / p.fnomin;
        let deflection = (p.fnomin / cz) * (p.dreff * (p.breff * fzr).atan() + p.freff * fzr);
        let r_omega = |w: f64| r0 * (p.q_re0 + p.q_v1 * (w * r0 / v0).powi(2));
        if omega_in != 0.0 {
            let ro = r_omega(omega_in);
            return (ro - deflection, ro, omega_in);
        }
        let mut re = 0.965 * r0;
        let mut omega = 0.0;
        let mut ro = r0;
        for _ in 0..100 {
            let old = re;
            omega = (x.kappa_user * x.vx + x.vx) / re;
            ro = r_omega(omega);
            re = ro - deflection;
            if (re - old).abs() <= 1e-9 {
                break;
            }
        }
        (re, ro, omega)
    }

    /// Vertical force of MF 6.2 at loaded radius `rl` (Besselink 2010 eq. 4-6 with camber terms).
    fn fz62(&self, x: &Point, omega: f64, r_omega: f64, rl: f64, fx: f64, fy: f64) -> (f64, f64) {
        let p = &self.p;
        let (r0, f0, g) = (p.unloaded_radius, p.fnomin, x.gamma);
        let ratio = rl / r_omega;
        let sfyg = (p.q_fys1 + p.q_fys2 * ratio + p.q_fys3 * ratio * ratio) * g;
        let rho_fr = (r_omega - rl).max(0.0);
        let rtw = (1.075 - 0.5 * p.aspect_ratio) * p.width;
        let rho_g = if g == 0.0 {
            0.0
        } else {
            ((p.q_cam1 * rl + p.q_cam2 * rl * rl) * g).powi(2) * (rtw / 8.0) * g.tan().abs()
                / ((p.q_cam1 * r_omega + p.q_cam2 * r_omega * r_omega) * g).powi(2)
                - p.q_cam3 * rho_fr * g.abs()
        };
        let rho = (rho_fr + rho_g).max(1e-12);
        let fcorr = (1.0 + p.q_v2 * (r0 / p.longvl) * omega.abs()
            - (p.q_fcx * fx / f0).powi(2)
            - ((rho / r0).powf(p.q_fcy2) * p.q_fcy * (fy - sfyg) / f0).powi(2))
            * (1.0 + p.pfz1 * x.dpi);
        (fcorr * (self.q_fz1 * rho / r0 + p.q_fz2 * (rho / r0).powi(2)) * f0, rho)
    }

    /// Deflection and loaded radius: MF 6.1 closed form, MF 6.2 solved for Rl.
    fn deflection(&self, x: &Point, omega: f64, r_omega: f64, fx: f64, fy: f64) -> (f64, f64) {
        let p = &self.p;
        let r0 = p.unloaded_radius;
        if p.fittyp as i64 == 62 {
            // Fz(Rl) falls as Rl rises: bracket the root between Romega (no
            // deflection) and half the radius, then Illinois regula falsi to 1e-9 FNOMIN.
            let f = |rl: f64| self.fz62(x, omega, r_omega, rl, fx, fy).0 - x.fz_user;
            let (mut lo, mut hi) = (0.5 * r_omega, r_omega);
            let (mut f_lo, mut f_hi) = (f(lo), f(hi));
            let mut x1 = if f_lo <= 0.0 { lo } else if f_hi >= 0.0 { hi } else { 0.5 * (lo + hi) };
            let mut side = 0;
            for _ in 0..200 {
                if f_lo <= 0.0 || f_hi >= 0.0 {
                    break;
                }
                x1 = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
                let y = f(x1);
                if y.abs() <= 1e-9 * p.fnomin {
                    break;
                }
                if y > 0.0 {
                    lo = x1;
                    f_lo = y;
                    if side == 1 {
                        f_hi *= 0.5;
                    }
                    side = 1;
                } else {
                    hi = x1;
                    f_hi = y;
                    if side == -1 {
                        f_lo *= 0.5;
                    }
                    side = -1;
                }
            }
            let rho = self.fz62(x, omega, r_omega, x1, fx, fy).1;
            (if x.fz == 0.0 { 1e-6 } else { rho }, x1)
        } else {
            let fz = x.fz_floor;
            let ext = (1.0 + p.q_v2 * (r0 / p.longvl) * omega.abs() - (p.q_fcx * fx / p.fnomin).powi(2) - (p.q_fcy * fy / p.fnomin).powi(2))
                * (1.0 + p.pfz1 * x.dpi)
                * p.fnomin;
            let c = -fz / ext;
            let (a, b) = (p.q_fz2, self.q_fz1);
            let xi = if a == 0.0 { -c / b } else { (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a) };
            let rho = (xi * r0).max(0.0);
            let rl = (r_omega - rho).max(0.0);
            (if fz == 0.0 { 1e-6 } else { rho }, rl)
        }
    }

    /// Crown contour of a motorcycle tire: an ellipse of semi-axes
    /// A*WIDTH/2 (lateral) and B*WIDTH/2 (radial) whose top touches the
    /// unloaded radius. At inclination gamma the contact is where its normal
    /// is vertical; returns (lateral offset, radius from the axle there).
    pub fn contour(&self, gamma: f64) -> (f64, f64) {
        let p = &self.p;
        if p.mc_contour_a == 0.0 {
            return (0.0, p.unloaded_radius);
        }
        let (a, b) = (0.5 * p.mc_contour_a * p.width, 0.5 * p.mc_contour_b * p.width);
        let (s, c) = gamma.sin_cos();
        let n = (a * a * s * s + b * b * c * c).sqrt();
        let (y, z) = (a * a * s / n, b * b * c / n);
        (y, p.unloaded_radius - b + z)
    }

    /// Steady-state evaluation of one point.
    pub fn evaluate(&self, u: &MfInput, mode: Mode) -> MfOutput {
        let p = &self.p;
        let mut clamped = 0;
        let x = self.point(u, mode, &mut clamped);
        let r0 = p.unloaded_radius;
        let (fx0, mux, kxk) = self.fx0(&x, mode);
        let lat = self.fy0(&x, x.gamma_s, mode);

        // Combined slip (4.E50-E67).
        let mut exa = p.rex1 + p.rex2 * x.dfz;
        if mode.limits {
            exa = exa.min(1.0);
        }
        let bxa = (p.rbx1 + p.rbx3 * x.gamma_s * x.gamma_s) * (p.rbx2 * x.kappa).atan().cos() * p.lxal;
        let gxa = magic_cos(bxa, p.rcx1, exa, x.alpha_s + p.rhx1) / magic_cos(bxa, p.rcx1, exa, p.rhx1);
        let fx = gxa * fx0;
        let gyk = self.gyk(&x, mode);
        let dvyk = lat.muy * x.fz * (p.rvy1 + p.rvy2 * x.dfz + p.rvy3 * x.gamma_s) * (p.rvy4 * x.alpha_s).atan().cos();
        let svyk = dvyk * (p.rvy5 * (p.rvy6 * x.kappa).atan()).sin() * p.lvyka * x.smooth;
        let fy = gyk * lat.fy0 + svyk;

        // Aligning moment (4.E31-E49, 4.E71-E78).
        let fzm = if mode.limits { if x.fz <= 0.0 { 0.0 } else { x.fz_floor } } else { x.fz };
        let (g, gs, dfz, dpi) = (x.gamma, x.gamma_s, x.dfz, x.dpi);
        let sht = p.qhz1 + p.qhz2 * dfz + (p.qhz3 + p.qhz4 * dfz) * gs;
        let kya_p = lat.kya + EPS * sgn1(lat.kya);
        let alphar = x.alpha_s + lat.shy + lat.svy / kya_p;
        let alphat = x.alpha_s + sht;
        let dt = (p.qdz1 + p.qdz2 * dfz) * (1.0 - p.ppz1 * dpi) * (1.0 + p.qdz3 * g + p.qdz4 * g * g) * fzm * (r0 / self.fz0_prime) * p.ltr;
        let bt = (p.qbz1 + p.qbz2 * dfz + p.qbz3 * dfz * dfz) * (1.0 + p.qbz4 * g + p.qbz5 * g.abs()) * p.lky / p.lmuy;
        let ct = p.qcz1;
        let mut et = (p.qez1 + p.qez2 * dfz + p.qez3 * dfz * dfz) * (1.0 + (p.qez4 + p.qez5 * gs) * (2.0 / PI) * (bt * ct * alphat).atan());
        if mode.limits {
            et = et.min(1.0);
        }
        let dr = fzm * r0
            * ((p.qdz6 + p.qdz7 * dfz) * p.lres + ((p.qdz8 + p.qdz9 * dfz) * (1.0 + p.ppz2 * dpi) + (p.qdz10 + p.qdz11 * dfz) * gs.abs()) * gs * p.lkzc)
            * p.lmuy
            * sgn(x.vx)
            * x.alpha_s.cos();
        let br = p.qbz9 * p.lky / p.lmuy + p.qbz10 * lat.by * lat.cy;
        let k_ratio2 = (kxk / kya_p).powi(2) * x.kappa * x.kappa;
        let equivalent = |a: f64| (a.tan().powi(2) + k_ratio2).sqrt().atan() * sgn(a);
        let (ar_eq, at_eq) = (equivalent(alphar), equivalent(alphat));
        let s = r0 * (p.ssz1 + p.ssz2 * fy / p.fnomin + (p.ssz3 + p.ssz4 * dfz) * g) * p.ls;
        let mzr = dr * (br * ar_eq).atan().cos() * x.smooth;
        let fy_prime = gyk * self.fy0(&x, 0.0, mode).fy0;
        let trail = dt * magic_cos(bt, ct, et, at_eq) * x.cos_alpha_prime * p.lfzo * x.smooth;
        let mz = -trail * fy_prime + mzr + s * fx;

        // Overturning couple (A49 of the MF 6.1 manual).
        let f0 = p.fnomin;
        let fzx = if x.fz < p.fzmin { x.fz * (x.fz / p.fzmin).powi(2) } else { x.fz };
        let mx = r0 * fzx * p.lmx
            * (p.qsx1 * p.lvmx - p.qsx2 * g * (1.0 + p.ppmx1 * dpi) + p.qsx3 * fy / f0
                + p.qsx4 * (p.qsx5 * (p.qsx6 * fzx / f0).powi(2).atan()).cos() * (p.qsx7 * g + p.qsx8 * (p.qsx9 * fy / f0).atan()).sin()
                + p.qsx10 * (p.qsx11 * fzx / f0).atan() * g)
            + r0 * p.lmx * (fy * (p.qsx13 + p.qsx14 * g.abs()) - fzx * p.qsx12 * g * g.abs());

        // Rolling resistance moment (A48), reduced through zero speed.
        let fzy = if x.fz_user < p.fzmin { x.fz_user * x.fz_user / p.fzmin } else { x.fz_user };
        let vr = x.vx / p.longvl;
        let mut my = -r0 * f0 * p.lmy
            * (p.qsy1 + p.qsy2 * fx / f0 + p.qsy3 * vr.abs() + p.qsy4 * vr.powi(4) + (p.qsy5 + p.qsy6 * fzy / f0) * g * g)
            * ((fzy / f0).powf(p.qsy7) * (x.p / p.nompres).powf(p.qsy8));
        if x.vx < 0.0 {
            my = -my;
        }
        let high = p.vxlow / x.vx.abs() - 1.0;
        let low = -1.0 - p.vxlow - high;
        let k = x.kappa_user;
        if k >= low && k <= high {
            my *= ((PI / 2.0) * (k + 1.0) / (high + 1.0)).sin();
        }
        if k < low {
            my = -my;
        }
        if x.vx == 0.0 {
            my = 0.0;
        }

        // Radii, deflection, contact patch, carcass stiffness, relaxation.
        let (re, r_omega, omega) = self.rolling(&x, u.omega);
        let (rho, rl) = self.deflection(&x, omega, r_omega, fx, fy);
        // On a motorcycle crown the wheel centre stands at r cos(gamma) + y sin(gamma)
        // above the contact point (y, r of the contour), not at R0.
        let (contact_y, r_contact) = self.contour(x.gamma);
        let rl = if p.mc_contour_a > 0.0 { rl + r_contact * x.gamma.cos() + contact_y * x.gamma.sin() - r0 } else { rl };
        let cz = x.fz / rho;
        let ncz = p.vertical_stiffness * (1.0 + p.pfz1 * dpi);
        let fz_patch = x.fz_user.min((r0 - p.rim_radius - p.bottom_offst) * ncz).max(0.0);
        let q = fz_patch / (ncz * r0);
        let a = r0 * (p.q_ra2 * q + p.q_ra1 * q.sqrt());
        let b = p.width * (p.q_rb2 * q + p.q_rb1 * q.cbrt());
        let cx = p.longitudinal_stiffness * (1.0 + p.pcfx1 * dfz + p.pcfx2 * dfz * dfz) * (1.0 + p.pcfx3 * dpi);
        let cy = p.lateral_stiffness * (1.0 + p.pcfy1 * dfz + p.pcfy2 * dfz * dfz) * (1.0 + p.pcfy3 * dpi);
        MfOutput {
            fx,
            fy,
            fz: x.fz_user,
            mx,
            my,
            mz,
            re,
            rho,
            rl,
            omega,
            a,
            b,
            trail,
            mzr,
            mux,
            muy: lat.muy,
            cx,
            cy,
            cz,
            kya: lat.kya,
            kxk,
            sigma_x: (kxk / cx).abs(),
            sigma_y: (lat.kya / cy).abs(),
            contact_y,
            clamped,
        }
    }
}

/// First-order slip relaxation (Pacejka 2012 sec. 7.2): the contact slips
/// kappa' and alpha' lag the wheel slips with relaxation lengths sigma,
/// d(kappa')/ds = (kappa - kappa')/sigma_x, integrated exactly over a step
/// of travelled distance |Vx| dt with sigma held at its start value.
#[derive(Debug, Clone, Default)]
pub struct Relaxation {
    pub kappa: f64,
    pub alpha: f64,
    started: bool,
}

impl Relaxation {
    /// Advances the lagged slips by dt and returns the input to evaluate.
    pub fn advance(&mut self, u: &MfInput, dt: f64, sigma_x: f64, sigma_y: f64) -> MfInput {
        if !self.started {
            self.kappa = u.kappa;
            self.alpha = u.alpha;
            self.started = true;
        } else {
            let s = u.vx.abs() * dt;
            let wx = if sigma_x > 0.0 { (-s / sigma_x).exp() } else { 0.0 };
            let wy = if sigma_y > 0.0 { (-s / sigma_y).exp() } else { 0.0 };
            self.kappa = u.kappa + (self.kappa - u.kappa) * wx;
            self.alpha = u.alpha + (self.alpha - u.alpha) * wy;
        }
        MfInput { kappa: self.kappa, alpha: self.alpha, ..*u }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tire() -> MagicFormula {
        let mut p = MfParams {
            unloaded_radius: 0.3, width: 0.2, aspect_ratio: 0.55, rim_radius: 0.2, inflpres: 2.2e5, nompres: 2.2e5,
            fnomin: 3000.0, vertical_stiffness: 2e5, longitudinal_stiffness: 3e5, lateral_stiffness: 1.5e5,
            fzmax: 10000.0, presmin: 1e5, presmax: 4e5, ..Default::default()
        };
        p.pcx1 = 1.6;
        p.pdx1 = 1.2;
        p.pkx1 = 20.0;
        p.pcy1 = 1.3;
        p.pdy1 = -1.1;
        p.pky1 = -15.0;
        p.pky2 = 1.7;
        p.qbz1 = 10.0;
        p.qcz1 = 1.1;
        p.qdz1 = 0.1;
        MagicFormula::new(p).unwrap()
    }

    #[test]
    fn slopes_at_zero_slip_are_the_slip_stiffnesses() {
        let mf = tire();
        let mode = Mode { limits: false, alpha_star: false };
        let at = |k: f64, a: f64| mf.evaluate(&MfInput { fz: 3000.0, kappa: k, alpha: a, vx: 20.0, ..Default::default() }, mode);
        let h = 1e-6;
        let kx = (at(h, 0.0).fx - at(-h, 0.0).fx) / (2.0 * h);
        let ky = (at(0.0, h).fy - at(0.0, -h).fy) / (2.0 * h);
        let o = at(0.0, 0.0);
        assert!((kx / o.kxk - 1.0).abs() < 1e-6, "{kx} vs {}", o.kxk);
        assert!((ky / o.kya - 1.0).abs() < 1e-6, "{ky} vs {}", o.kya);
    }

    #[test]
    fn unsupported_version_is_named() {
        let p = MfParams { fittyp: 52.0, ..Default::default() };
        let e = MagicFormula::new(p).unwrap_err();
        assert_eq!(e.key, "MODEL.FITTYP");
    }

    #[test]
    fn relaxation_tends_to_the_input() {
        let mut r = Relaxation::default();
        let u0 = MfInput { alpha: 0.0, vx: 10.0, ..Default::default() };
        r.advance(&u0, 0.01, 0.3, 0.3);
        let u = MfInput { alpha: 0.1, ..u0 };
        // After travelling one relaxation length the lag is e^-1 of the step.
        for _ in 0..3 {
            r.advance(&u, 0.01, 0.3, 0.3);
        }
        assert!((r.alpha - 0.1 * (1.0 - (-1.0f64).exp())).abs() < 1e-12);
    }

    #[test]
    fn contour_places_the_contact_on_the_crown() {
        let mut mf = tire();
        mf.params_mut().mc_contour_a = 1.0;
        mf.params_mut().mc_contour_b = 1.0;
        // A circular crown of radius w/2 = 0.1 m: the contact moves by 0.1 sin(gamma)
        // and the wheel centre stands at (R0 - 0.1) cos(gamma) + 0.1 (a torus).
        let g = 0.5f64;
        let (y, r) = mf.contour(g);
        assert!((y - 0.1 * g.sin()).abs() < 1e-12);
        assert!((r * g.cos() + y * g.sin() - (0.2 * g.cos() + 0.1)).abs() < 1e-12);
    }
}
