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

use schemars::JsonSchema;
use serde::Deserialize;

use super::fastmath::FastMath;
use crate::ConfigError;

const EPS: f64 = 1e-6; // Pacejka (4.E6a): keeps divisions away from zero

/// MATLAB's sign: 0 at 0.
#[inline(always)]
fn sgn(x: f64) -> f64 {
    if x > 0.0 { 1.0 } else if x < 0.0 { -1.0 } else { 0.0 }
}

/// Sign that is 1 at 0 (for the epsilon guards of the book).
#[inline(always)]
fn sgn1(x: f64) -> f64 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

/// cos(atan(x)), without the two transcendental calls.
#[inline(always)]
fn cos_atan(x: f64) -> f64 {
    1.0 / (1.0 + x * x).sqrt()
}

/// The wheel spin rate from the slip ratio: kappa = (omega R - vx) / vx
/// (docs/conventions.md), so omega = vx (1 + kappa) / R. The one formula of
/// the core: the Magic Formula uses it with its effective rolling radius Re,
/// the tire component with Re where a Magic Formula gives it.
#[inline]
pub fn wheel_spin(vx: f64, kappa: f64, radius: f64) -> f64 {
    vx * (1.0 + kappa) / radius
}

/// The Magic Formula sine with shape C, stiffness factor B and curvature E.
#[inline(always)]
fn magic(b: f64, c: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    (c * (bx - e * (bx - bx.fast_atan())).fast_atan()).fast_sin()
}

/// The cosine form used for the weighting functions and the trail.
#[inline(always)]
fn magic_cos(b: f64, c: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    (c * (bx - e * (bx - bx.fast_atan())).fast_atan()).fast_cos()
}

macro_rules! parameters {
    ($( $name:ident = $default:expr ),* $(,)?) => {
        /// The coefficients of a `.tir` property file, SI units, named as in
        /// the file (lower case here). Missing coefficients are 0, missing
        /// scaling factors 1.
        #[derive(Debug, Clone, Deserialize, JsonSchema)]
        #[serde(default, rename_all = "SCREAMING_SNAKE_CASE", deny_unknown_fields)]
        pub struct MfParams { $( pub $name: f64, )* }

        impl MfParams {
            /// Parses the coefficients (keys as in a `.tir` file); errors name `params.KEY`.
            pub fn from_json(text: &str) -> Result<Self, ConfigError> {
                crate::contract::from_json("params", text)
            }
        }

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
    fnomin = 0.0, vertical_stiffness = 0.0, vertical_damping = 0.0, mc_contour_a = 0.0, mc_contour_b = 0.0,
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

/// One operating point, SI. `pressure` is the gauge inflation pressure the
/// equations read, as given (a tire's pressure, or INFLPRES of the file:
/// the caller chooses, the core has no default); `omega` the wheel spin
/// rate, or None: free rolling at this slip (solved for with the effective
/// rolling radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MfInput {
    pub fz: f64,
    pub kappa: f64,
    pub alpha: f64,
    pub gamma: f64,
    pub vx: f64,
    pub pressure: f64,
    pub omega: Option<f64>,
}

impl MfInput {
    /// The inputs by name, in field order (the fast path `forces_batch` takes
    /// the first six; `omega` may be left out).
    pub const NAMES: [&'static str; 7] = ["fz", "kappa", "alpha", "gamma", "vx", "pressure", "omega"];

    /// Load `fz`, speed `vx` and gauge `pressure`, no slip, no camber, free rolling.
    pub fn at(fz: f64, vx: f64, pressure: f64) -> Self {
        Self { fz, kappa: 0.0, alpha: 0.0, gamma: 0.0, vx, pressure, omega: None }
    }
}

/// The inputs of `MagicFormula::vertical_force` by name: the deflection, the
/// `MfInput` fields it reads, the forces, and the spin (which may be left out).
pub const VERTICAL_FORCE_INPUTS: [&str; 7] = ["deflection", "gamma", "vx", "pressure", "fx", "fy", "omega"];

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

/// A batch of N values, one per lane. The force equations are written as
/// stages of lane-wise loops (`lanes`) that the compiler vectorizes; N = 1 is
/// the scalar evaluation, so both paths are one piece of code.
type Lanes<const N: usize> = [f64; N];

/// `lanes!(|i| expr)`: the lanes of `expr` for i in 0..N, as a plain loop in
/// place (a closure call would not be inlined, and the loop not vectorized).
macro_rules! lanes {
    (|$i:ident| $e:expr) => {{
        let mut out = [0.0; N];
        for $i in 0..N {
            out[$i] = $e;
        }
        out
    }};
}

/// The equivalent slip angle atan(sqrt(tan^2 a + k2)) sgn(a) of (A54, A55).
#[inline(always)]
fn equivalent(a: f64, k2: f64) -> f64 {
    (a.fast_tan().powi(2) + k2).sqrt().fast_atan() * sgn(a)
}

/// N operating points, as `MfInput` lane by lane.
struct Batch<const N: usize> {
    fz: Lanes<N>,
    kappa: Lanes<N>,
    alpha: Lanes<N>,
    gamma: Lanes<N>,
    vx: Lanes<N>,
    pressure: Lanes<N>,
}

impl From<&MfInput> for Batch<1> {
    fn from(u: &MfInput) -> Self {
        Self { fz: [u.fz], kappa: [u.kappa], alpha: [u.alpha], gamma: [u.gamma], vx: [u.vx], pressure: [u.pressure] }
    }
}

/// Inputs after the limit checks, with what the equations need of them.
struct Point<const N: usize> {
    fz: Lanes<N>,
    /// Fz with the FZMIN floor (aligning moment, loaded radius).
    fz_floor: Lanes<N>,
    fz_user: Lanes<N>,
    kappa: Lanes<N>,
    kappa_user: Lanes<N>,
    gamma: Lanes<N>,
    vx: Lanes<N>,
    p: Lanes<N>,
    dfz: Lanes<N>,
    dpi: Lanes<N>,
    alpha_s: Lanes<N>,
    gamma_s: Lanes<N>,
    cos_alpha_prime: Lanes<N>,
    /// 1 above VXLOW; the smooth low-speed reduction below.
    smooth: Lanes<N>,
    clamped: [u32; N],
}

/// What the combined-slip part of an evaluation gives.
struct Combined<const N: usize> {
    fx: Lanes<N>,
    fy: Lanes<N>,
    mz: Lanes<N>,
    trail: Lanes<N>,
    mzr: Lanes<N>,
    mux: Lanes<N>,
    muy: Lanes<N>,
    kya: Lanes<N>,
    kxk: Lanes<N>,
}

/// Pure-slip lateral quantities reused by the combined forces and Mz.
struct Lateral<const N: usize> {
    fy0: Lanes<N>,
    muy: Lanes<N>,
    kya: Lanes<N>,
    /// Camber stiffness dFy/dgamma* at zero slip and camber (Kyg0).
    kyg: Lanes<N>,
    shy: Lanes<N>,
    svy: Lanes<N>,
    by: Lanes<N>,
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

    #[inline(always)]
    fn point<const N: usize>(&self, u: &Batch<N>, mode: Mode) -> Point<N> {
        let p = &self.p;
        let fz_user: Lanes<N> = lanes!(|i| u.fz[i].max(0.0));
        let pressure0 = u.pressure;
        let (fz, fz_floor, kappa, alpha, gamma, pressure, smooth, clamped) = if mode.limits {
            let low = |i: usize| u.vx[i].abs() <= p.vxlow;
            let smooth: Lanes<N> = lanes!(|i| if low(i) { 1.0 - 0.5 * (1.0 + (PI * u.vx[i] / p.vxlow).fast_cos()) } else { 1.0 });
            let kappa: Lanes<N> = lanes!(|i| if low(i) { u.kappa[i] * (u.vx[i] / p.vxlow).abs() } else { u.kappa[i] });
            let alpha: Lanes<N> = lanes!(|i| {
                let speed_sum = u.vx[i].abs() + (u.alpha[i].fast_tan() * u.vx[i]).abs();
                if speed_sum < p.vxlow { u.alpha[i] * speed_sum / p.vxlow } else { u.alpha[i] }
            });
            let outside = |x: f64, lo: f64, hi: f64, bit: u32| if x < lo || x > hi { bit } else { 0 };
            let mut clamped = [0u32; N];
            clamped.iter_mut().enumerate().for_each(|(i, c)| *c = {
                let f = fz_user[i];
                (if low(i) { limit::LOW_SPEED } else { 0 })
                    | outside(alpha[i], p.alpmin, p.alpmax, limit::ALPHA)
                    | outside(u.gamma[i], p.cammin, p.cammax, limit::GAMMA)
                    | outside(pressure0[i], p.presmin, p.presmax, limit::PRESSURE)
                    | outside(kappa[i], p.kpumin, p.kpumax, limit::KAPPA)
                    | if f > p.fzmax || (f > 0.0 && f < p.fzmin) { limit::FZ } else { 0 }
            });
            let fz: Lanes<N> = lanes!(|i| fz_user[i].min(p.fzmax));
            (
                fz,
                lanes!(|i| fz[i].max(p.fzmin)),
                lanes!(|i| kappa[i].clamp(p.kpumin, p.kpumax)),
                lanes!(|i| alpha[i].clamp(p.alpmin, p.alpmax)),
                lanes!(|i| u.gamma[i].clamp(p.cammin, p.cammax)),
                lanes!(|i| pressure0[i].clamp(p.presmin, p.presmax)),
                smooth,
                clamped,
            )
        } else {
            (fz_user, fz_user, u.kappa, u.alpha, u.gamma, pressure0, [1.0; N], [0; N])
        };
        let tan_alpha: Lanes<N> = lanes!(|i| alpha[i].fast_tan());
        let (alpha_s, gamma_s) = if mode.alpha_star {
            (lanes!(|i| tan_alpha[i] * sgn(u.vx[i])), lanes!(|i| gamma[i].fast_sin()))
        } else {
            (alpha, gamma)
        };
        let cos_alpha_prime: Lanes<N> = lanes!(|i| {
            let (vx, vsy) = (u.vx[i], tan_alpha[i] * u.vx[i].abs());
            let vc = (vx * vx + vsy * vsy).sqrt();
            vx / (vc + EPS * sgn1(vc))
        });
        Point {
            dfz: lanes!(|i| (fz[i] - self.fz0_prime) / self.fz0_prime),
            dpi: lanes!(|i| (pressure[i] - p.nompres) / p.nompres),
            fz,
            fz_floor,
            fz_user,
            kappa,
            kappa_user: u.kappa,
            gamma,
            vx: u.vx,
            p: pressure,
            alpha_s,
            gamma_s,
            cos_alpha_prime,
            smooth,
            clamped,
        }
    }

    /// Pure longitudinal slip: Fx0, mu_x and the slip stiffness (4.E9-E18).
    #[inline(always)]
    fn fx0<const N: usize>(&self, x: &Point<N>, mode: Mode) -> (Lanes<N>, Lanes<N>, Lanes<N>) {
        let p = &self.p;
        let cx = p.pcx1 * p.lcx;
        let mux: Lanes<N> = lanes!(|i| {
            let (dfz, dpi, g) = (x.dfz[i], x.dpi[i], x.gamma[i]);
            let mu = (p.pdx1 + p.pdx2 * dfz) * (1.0 + p.ppx3 * dpi + p.ppx4 * dpi * dpi) * (1.0 - p.pdx3 * g * g) * p.lmux;
            if x.fz[i] == 0.0 { 0.0 } else { mu }
        });
        let kxk: Lanes<N> = lanes!(|i| {
            let (dfz, dpi) = (x.dfz[i], x.dpi[i]);
            x.fz[i] * (p.pkx1 + p.pkx2 * dfz) * (p.pkx3 * dfz).fast_exp() * (1.0 + p.ppx1 * dpi + p.ppx2 * dpi * dpi) * p.lkx
        });
        let fx0: Lanes<N> = lanes!(|i| {
            let dfz = x.dfz[i];
            let dx = mux[i] * x.fz[i];
            let bx = kxk[i] / (cx * dx + EPS * sgn1(dx));
            let kx = x.kappa[i] + (p.phx1 + p.phx2 * dfz) * p.lhx * x.smooth[i];
            let svx = x.fz[i] * (p.pvx1 + p.pvx2 * dfz) * p.lvx * p.lmux * x.smooth[i];
            let ex = (p.pex1 + p.pex2 * dfz + p.pex3 * dfz * dfz) * (1.0 - p.pex4 * sgn(kx)) * p.lex;
            let ex = if mode.limits { ex.min(1.0) } else { ex };
            let f = dx * magic(bx, cx, ex, kx) + svx;
            if x.vx[i] < 0.0 { -f } else { f }
        });
        (fx0, mux, kxk)
    }

    /// Pure side slip (4.E19-E30), at the camber `gamma_s` given.
    #[inline(always)]
    fn fy0<const N: usize>(&self, x: &Point<N>, gamma_s: &Lanes<N>, mode: Mode) -> Lateral<N> {
        let p = &self.p;
        let f0 = self.fz0_prime;
        let kya: Lanes<N> = lanes!(|i| {
            let (dpi, g) = (x.dpi[i], gamma_s[i]);
            p.pky1 * f0 * (1.0 + p.ppy1 * dpi) * (1.0 - p.pky3 * g.abs())
                * (p.pky4 * ((x.fz[i] / f0) / ((p.pky2 + p.pky5 * g * g) * (1.0 + p.ppy2 * dpi))).fast_atan()).fast_sin()
                * p.lky
        });
        let kyg0: Lanes<N> = lanes!(|i| x.fz[i] * (p.pky6 + p.pky7 * x.dfz[i]) * (1.0 + p.ppy5 * x.dpi[i]) * p.lkyc);
        let muy: Lanes<N> = lanes!(|i| {
            let (dfz, dpi, g) = (x.dfz[i], x.dpi[i], gamma_s[i]);
            let mu = (p.pdy1 + p.pdy2 * dfz) * (1.0 + p.ppy3 * dpi + p.ppy4 * dpi * dpi) * (1.0 - p.pdy3 * g * g) * p.lmuy;
            if x.fz[i] == 0.0 { 0.0 } else { mu }
        });
        let cy = p.pcy1 * p.lcy;
        let by: Lanes<N> = lanes!(|i| {
            let dy = muy[i] * x.fz[i];
            kya[i] / (cy * dy + EPS * sgn1(dy))
        });
        let shy_load = |i: usize| (p.phy1 + p.phy2 * x.dfz[i]) * p.lhy;
        let svy_load = |i: usize| x.fz[i] * (p.pvy1 + p.pvy2 * x.dfz[i]) * p.lvy * p.lmuy;
        let (shy, svy, fy0) = if p.pcyg1 != 0.0 {
            // Motorcycle form: camber enters through its own Magic Formula term
            // whose slope at zero is the camber stiffness Kyg0.
            let cg = p.pcyg1;
            let shy: Lanes<N> = lanes!(|i| shy_load(i) * x.smooth[i]);
            let svy: Lanes<N> = lanes!(|i| svy_load(i) * x.smooth[i]);
            let fy0: Lanes<N> = lanes!(|i| {
                let dy = muy[i] * x.fz[i];
                let bg = kyg0[i] / (cg * dy + EPS * sgn1(dy));
                let eg = (p.peyg1 + p.peyg2 * x.dfz[i]).min(1.0);
                let ay = x.alpha_s[i] + shy[i];
                // Sharp et al.'s curvature depends on camber (their pEy2 gamma^2 and
                // pEy4 gamma sgn(alpha): PEY5 and PEY4 of the book's product form).
                let ey = self.ey(x.dfz[i], gamma_s[i], ay, mode);
                let (bya, bga) = (by[i] * ay, bg * gamma_s[i]);
                let arg = cy * (bya - ey * (bya - bya.fast_atan())).fast_atan() + cg * (bga - eg * (bga - bga.fast_atan())).fast_atan();
                dy * arg.fast_sin() + svy[i]
            });
            (shy, svy, fy0)
        } else {
            let svyg = |i: usize| x.fz[i] * (p.pvy3 + p.pvy4 * x.dfz[i]) * gamma_s[i] * p.lkyc * p.lmuy;
            let shy: Lanes<N> = lanes!(|i| (shy_load(i) + (kyg0[i] * gamma_s[i] - svyg(i)) / (kya[i] + EPS * sgn1(kya[i]))) * x.smooth[i]);
            let svy: Lanes<N> = lanes!(|i| (svy_load(i) + svyg(i)) * x.smooth[i]);
            let fy0: Lanes<N> = lanes!(|i| {
                let ay = x.alpha_s[i] + shy[i];
                let ey = self.ey(x.dfz[i], gamma_s[i], ay, mode);
                muy[i] * x.fz[i] * magic(by[i], cy, ey, ay) + svy[i]
            });
            (shy, svy, fy0)
        };
        let fy0: Lanes<N> = lanes!(|i| if mode.alpha_star && x.vx[i] < 0.0 { -fy0[i] } else { fy0[i] });
        Lateral { fy0, muy, kya, kyg: kyg0, shy, svy, by, cy }
    }

    #[inline(always)]
    fn ey(&self, dfz: f64, gamma_s: f64, ay: f64, mode: Mode) -> f64 {
        let p = &self.p;
        let ey = (p.pey1 + p.pey2 * dfz) * (1.0 + p.pey5 * gamma_s * gamma_s - (p.pey3 + p.pey4 * gamma_s) * sgn1(ay)) * p.ley;
        if mode.limits { ey.min(1.0) } else { ey }
    }

    /// Weighting of Fy by longitudinal slip (4.E59-E65).
    #[inline(always)]
    fn gyk<const N: usize>(&self, x: &Point<N>, mode: Mode) -> Lanes<N> {
        let p = &self.p;
        lanes!(|i| {
            let eyk = p.rey1 + p.rey2 * x.dfz[i];
            let eyk = if mode.limits { eyk.min(1.0) } else { eyk };
            let gs = x.gamma_s[i];
            let byk = (p.rby1 + p.rby4 * gs * gs) * cos_atan(p.rby2 * (x.alpha_s[i] - p.rby3)) * p.lyka;
            let shyk = p.rhy1 + p.rhy2 * x.dfz[i];
            magic_cos(byk, p.rcy1, eyk, x.kappa[i] + shyk) / magic_cos(byk, p.rcy1, eyk, shyk)
        })
    }

    /// Effective rolling radius and wheel speed: for a given omega, or solved
    /// with the slip (kappa Vx + Vx = Re omega) when omega is None.
    fn rolling(&self, x: &Point<1>, omega_in: Option<f64>) -> (f64, f64, f64) {
        self.rolling_at(x.fz_user[0], x.dpi[0], x.kappa_user[0], x.vx[0], omega_in)
    }

    /// `rolling` from the load, the pressure term dpi, the wheel's slip and speed.
    fn rolling_at(&self, fz: f64, dpi: f64, kappa: f64, vx: f64, omega_in: Option<f64>) -> (f64, f64, f64) {
        let p = &self.p;
        let (r0, v0) = (p.unloaded_radius, p.longvl);
        let cz = p.vertical_stiffness * (1.0 + p.pfz1 * dpi);
        let fzr = fz / p.fnomin;
        let deflection = (p.fnomin / cz) * (p.dreff * (p.breff * fzr).fast_atan() + p.freff * fzr);
        let r_omega = |w: f64| r0 * (p.q_re0 + p.q_v1 * (w * r0 / v0).powi(2));
        if let Some(w) = omega_in {
            let ro = r_omega(w);
            return (ro - deflection, ro, w);
        }
        let mut re = 0.965 * r0;
        let mut omega = 0.0;
        let mut ro = r0;
        for _ in 0..100 {
            let old = re;
            omega = wheel_spin(vx, kappa, re);
            ro = r_omega(omega);
            re = ro - deflection;
            if (re - old).abs() <= 1e-9 {
                break;
            }
        }
        (re, ro, omega)
    }

    /// The effective rolling radius Re and the wheel spin rate of a wheel at
    /// load `fz`, forward speed `vx` and slip ratio `kappa` (the wheel's, not
    /// a lagged contact slip), gauge `pressure`: omega =
    /// `wheel_spin(vx, kappa, Re)` with Re at that omega (fixed point, as
    /// `evaluate` when omega is not given). With limits, the pressure is
    /// clamped to the file's range as in `evaluate`.
    pub fn spin(&self, fz: f64, vx: f64, kappa: f64, pressure: f64, mode: Mode) -> (f64, f64) {
        let p = &self.p;
        let pr = if mode.limits { pressure.clamp(p.presmin, p.presmax) } else { pressure };
        let (re, _, omega) = self.rolling_at(fz.max(0.0), (pr - p.nompres) / p.nompres, kappa, vx, None);
        (re, omega)
    }

    /// The effective rolling radius of a wheel spinning at `omega` under load
    /// `fz` at gauge `pressure`, m (as `spin`, the spin given).
    pub fn effective_radius(&self, fz: f64, pressure: f64, omega: f64) -> f64 {
        let p = &self.p;
        self.rolling_at(fz.max(0.0), (pressure - p.nompres) / p.nompres, 0.0, 0.0, Some(omega)).0
    }

    /// The slip stiffnesses at zero slip of the operating point `u` (its
    /// slips are not used; its camber is, for Kya): dFx/dkappa (Kxk),
    /// dFy/dalpha (Kya, negative in ISO-W) and dFy/dgamma at zero camber
    /// (Kyg0, the camber stiffness).
    pub fn slip_stiffnesses(&self, u: &MfInput, mode: Mode) -> (f64, f64, f64) {
        let x = self.point(&Batch::from(&MfInput { kappa: 0.0, alpha: 0.0, ..*u }), mode);
        let (_, _, kxk) = self.fx0(&x, mode);
        let kya = self.fy0(&x, &x.gamma_s, mode).kya[0];
        let kyg = self.fy0(&x, &[0.0], mode).kyg[0];
        (kxk[0], kya, kyg)
    }

    /// Vertical force of MF 6.2 at loaded radius `rl` (Besselink 2010 eq. 4-6 with camber terms).
    fn fz62(&self, x: &Point<1>, omega: f64, r_omega: f64, rl: f64, fx: f64, fy: f64) -> (f64, f64) {
        let p = &self.p;
        let (r0, f0, g) = (p.unloaded_radius, p.fnomin, x.gamma[0]);
        let ratio = rl / r_omega;
        let sfyg = (p.q_fys1 + p.q_fys2 * ratio + p.q_fys3 * ratio * ratio) * g;
        let rho_fr = (r_omega - rl).max(0.0);
        let rtw = (1.075 - 0.5 * p.aspect_ratio) * p.width;
        let rho_g = if g == 0.0 {
            0.0
        } else {
            ((p.q_cam1 * rl + p.q_cam2 * rl * rl) * g).powi(2) * (rtw / 8.0) * g.fast_tan().abs()
                / ((p.q_cam1 * r_omega + p.q_cam2 * r_omega * r_omega) * g).powi(2)
                - p.q_cam3 * rho_fr * g.abs()
        };
        let rho = (rho_fr + rho_g).max(1e-12);
        let fcorr = (1.0 + p.q_v2 * (r0 / p.longvl) * omega.abs()
            - (p.q_fcx * fx / f0).powi(2)
            - ((rho / r0).powf(p.q_fcy2) * p.q_fcy * (fy - sfyg) / f0).powi(2))
            * (1.0 + p.pfz1 * x.dpi[0]);
        (fcorr * (self.q_fz1 * rho / r0 + p.q_fz2 * (rho / r0).powi(2)) * f0, rho)
    }

    /// Deflection and loaded radius: MF 6.1 closed form, MF 6.2 solved for Rl.
    fn deflection(&self, x: &Point<1>, omega: f64, r_omega: f64, fx: f64, fy: f64) -> (f64, f64) {
        let p = &self.p;
        let r0 = p.unloaded_radius;
        if p.fittyp as i64 == 62 {
            // Fz(Rl) falls as Rl rises: bracket the root between Romega (no
            // deflection) and half the radius, then Illinois regula falsi to 1e-9 FNOMIN.
            let f = |rl: f64| self.fz62(x, omega, r_omega, rl, fx, fy).0 - x.fz_user[0];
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
            (if x.fz[0] == 0.0 { 1e-6 } else { rho }, x1)
        } else {
            let fz = x.fz_floor[0];
            let ext = (1.0 + p.q_v2 * (r0 / p.longvl) * omega.abs() - (p.q_fcx * fx / p.fnomin).powi(2) - (p.q_fcy * fy / p.fnomin).powi(2))
                * (1.0 + p.pfz1 * x.dpi[0])
                * p.fnomin;
            let c = -fz / ext;
            let (a, b) = (p.q_fz2, self.q_fz1);
            let xi = if a == 0.0 { -c / b } else { (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a) };
            let rho = (xi * r0).max(0.0);
            let rl = (r_omega - rho).max(0.0);
            (if fz == 0.0 { 1e-6 } else { rho }, rl)
        }
    }

    /// Vertical force from the radial deflection `rho = R_omega - Rl` (free
    /// radius at this speed minus loaded radius): MF 6.1's load-deflection law
    /// (with the speed, Fx, Fy and pressure terms), or MF 6.2's with its camber
    /// terms. `u.fz` is not used, nor the slip angle; with `u.omega` None the
    /// wheel rolls freely at `u.kappa`: its spin is that of `spin` at the load
    /// found (a fixed point; Re depends only weakly on Fz).
    pub fn vertical_force(&self, u: &MfInput, deflection: f64, fx: f64, fy: f64) -> f64 {
        let p = &self.p;
        if deflection <= 0.0 {
            return 0.0;
        }
        let r0 = p.unloaded_radius;
        // The pressure and camber the load laws read (no limit checks: the deflection is given).
        let free = Mode { limits: false, alpha_star: false };
        let x = self.point(&Batch::from(&MfInput { fz: p.fnomin, ..*u }), free);
        let at = |omega: f64| {
            let r_omega = r0 * (p.q_re0 + p.q_v1 * (omega * r0 / p.longvl).powi(2));
            if p.fittyp as i64 == 62 {
                self.fz62(&x, omega, r_omega, r_omega - deflection, fx, fy).0.max(0.0)
            } else {
                let ext = (1.0 + p.q_v2 * (r0 / p.longvl) * omega.abs() - (p.q_fcx * fx / p.fnomin).powi(2) - (p.q_fcy * fy / p.fnomin).powi(2))
                    * (1.0 + p.pfz1 * x.dpi[0])
                    * p.fnomin;
                let q = deflection / r0;
                (ext * (self.q_fz1 * q + p.q_fz2 * q * q)).max(0.0)
            }
        };
        if let Some(w) = u.omega {
            return at(w);
        }
        let mut fz = at(wheel_spin(u.vx, u.kappa, r0));
        for _ in 0..50 {
            let next = at(self.spin(fz, u.vx, u.kappa, u.pressure, free).1);
            let done = (next - fz).abs() <= 1e-12 * next.max(1.0);
            fz = next;
            if done {
                break;
            }
        }
        fz
    }

    /// The load on a wheel pressed `deflection` into the road (m, along the
    /// road normal) and deflecting at `rate` (m/s, positive pressing in):
    /// the load-deflection law of `vertical_force` plus VERTICAL_DAMPING
    /// times the rate, never pulling (0 when the sum is negative, and in the
    /// air, deflection <= 0).
    pub fn normal_load(&self, u: &MfInput, deflection: f64, rate: f64, fx: f64, fy: f64) -> f64 {
        if deflection <= 0.0 {
            return 0.0;
        }
        (self.vertical_force(u, deflection, fx, fy) + self.p.vertical_damping * rate).max(0.0)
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

    /// Combined-slip forces and aligning moment (4.E50-E78): the part of an
    /// evaluation that simulation loops need at every step.
    #[inline(always)]
    fn combined<const N: usize>(&self, x: &Point<N>, mode: Mode) -> Combined<N> {
        let p = &self.p;
        let r0 = p.unloaded_radius;
        let (fx0, mux, kxk) = self.fx0(x, mode);
        let lat = self.fy0(x, &x.gamma_s, mode);
        let limit1 = |v: f64| if mode.limits { v.min(1.0) } else { v };

        // Combined slip (4.E50-E67).
        let fx: Lanes<N> = lanes!(|i| {
            let exa = limit1(p.rex1 + p.rex2 * x.dfz[i]);
            let gs = x.gamma_s[i];
            let bxa = (p.rbx1 + p.rbx3 * gs * gs) * cos_atan(p.rbx2 * x.kappa[i]) * p.lxal;
            magic_cos(bxa, p.rcx1, exa, x.alpha_s[i] + p.rhx1) / magic_cos(bxa, p.rcx1, exa, p.rhx1) * fx0[i]
        });
        let gyk = self.gyk(x, mode);
        let fy: Lanes<N> = lanes!(|i| {
            let dvyk = lat.muy[i] * x.fz[i] * (p.rvy1 + p.rvy2 * x.dfz[i] + p.rvy3 * x.gamma_s[i]) * cos_atan(p.rvy4 * x.alpha_s[i]);
            let svyk = dvyk * (p.rvy5 * (p.rvy6 * x.kappa[i]).fast_atan()).fast_sin() * p.lvyka * x.smooth[i];
            gyk[i] * lat.fy0[i] + svyk
        });

        // Aligning moment (4.E31-E49, 4.E71-E78).
        let kya_p: Lanes<N> = lanes!(|i| lat.kya[i] + EPS * sgn1(lat.kya[i]));
        let k_ratio2: Lanes<N> = lanes!(|i| (kxk[i] / kya_p[i]).powi(2) * x.kappa[i] * x.kappa[i]);
        // The equivalent slip angles of the residual torque and the trail (A54, A55).
        let ar_eq: Lanes<N> = lanes!(|i| equivalent(x.alpha_s[i] + lat.shy[i] + lat.svy[i] / kya_p[i], k_ratio2[i]));
        let sht = |i: usize| p.qhz1 + p.qhz2 * x.dfz[i] + (p.qhz3 + p.qhz4 * x.dfz[i]) * x.gamma_s[i];
        let at_eq: Lanes<N> = lanes!(|i| equivalent(x.alpha_s[i] + sht(i), k_ratio2[i]));
        let fzm: Lanes<N> = lanes!(|i| if mode.limits { if x.fz[i] <= 0.0 { 0.0 } else { x.fz_floor[i] } } else { x.fz[i] });
        let ct = p.qcz1;
        let bt: Lanes<N> = lanes!(|i| {
            let (g, dfz) = (x.gamma[i], x.dfz[i]);
            (p.qbz1 + p.qbz2 * dfz + p.qbz3 * dfz * dfz) * (1.0 + p.qbz4 * g + p.qbz5 * g.abs()) * p.lky / p.lmuy
        });
        let trail: Lanes<N> = lanes!(|i| {
            let (g, gs, dfz, dpi) = (x.gamma[i], x.gamma_s[i], x.dfz[i], x.dpi[i]);
            let dt = (p.qdz1 + p.qdz2 * dfz) * (1.0 - p.ppz1 * dpi) * (1.0 + p.qdz3 * g + p.qdz4 * g * g) * fzm[i] * (r0 / self.fz0_prime) * p.ltr;
            let alphat = x.alpha_s[i] + sht(i);
            let et = limit1((p.qez1 + p.qez2 * dfz + p.qez3 * dfz * dfz) * (1.0 + (p.qez4 + p.qez5 * gs) * (2.0 / PI) * (bt[i] * ct * alphat).fast_atan()));
            dt * magic_cos(bt[i], ct, et, at_eq[i]) * x.cos_alpha_prime[i] * p.lfzo * x.smooth[i]
        });
        let mzr: Lanes<N> = lanes!(|i| {
            let (gs, dfz, dpi) = (x.gamma_s[i], x.dfz[i], x.dpi[i]);
            let dr = fzm[i] * r0
                * ((p.qdz6 + p.qdz7 * dfz) * p.lres + ((p.qdz8 + p.qdz9 * dfz) * (1.0 + p.ppz2 * dpi) + (p.qdz10 + p.qdz11 * dfz) * gs.abs()) * gs * p.lkzc)
                * p.lmuy
                * sgn(x.vx[i])
                * x.alpha_s[i].fast_cos();
            let br = p.qbz9 * p.lky / p.lmuy + p.qbz10 * lat.by[i] * lat.cy;
            dr * cos_atan(br * ar_eq[i]) * x.smooth[i]
        });
        // Fy' of (4.E74): the side force at zero camber, weighted by Gyk.
        let flat = self.fy0(x, &[0.0; N], mode).fy0;
        let mz: Lanes<N> = lanes!(|i| {
            let s = r0 * (p.ssz1 + p.ssz2 * fy[i] / p.fnomin + (p.ssz3 + p.ssz4 * x.dfz[i]) * x.gamma[i]) * p.ls;
            -trail[i] * gyk[i] * flat[i] + mzr[i] + s * fx[i]
        });
        Combined { fx, fy, mz, trail, mzr, mux, muy: lat.muy, kya: lat.kya, kxk }
    }

    /// Fx, Fy and Mz only (no radii, patch or rolling resistance): the fast path.
    pub fn forces(&self, u: &MfInput, mode: Mode) -> (f64, f64, f64) {
        let c = self.combined(&self.point(&Batch::from(u), mode), mode);
        (c.fx[0], c.fy[0], c.mz[0])
    }

    /// Fx, Fy, Mz over arrays (inputs fz, kappa, alpha, gamma, vx, pressure
    /// of one length): the fast path, in vectorized blocks on CPUs with
    /// AVX-512 or AVX2 and FMA (chosen at run time), plain blocks elsewhere.
    pub fn forces_batch(&self, inputs: [&[f64]; 6], mode: Mode, fx: &mut [f64], fy: &mut [f64], mz: &mut [f64]) {
        let n = inputs[0].len();
        assert!(inputs.iter().all(|c| c.len() == n) && fx.len() == n && fy.len() == n && mz.len() == n);
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY (both): the CPU has the features the function is compiled for.
            if is_x86_feature_detected!("avx512f") {
                return unsafe { self.forces_avx512(inputs, mode, fx, fy, mz) };
            }
            if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
                return unsafe { self.forces_avx2(inputs, mode, fx, fy, mz) };
            }
        }
        self.forces_blocks(inputs, mode, fx, fy, mz)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn forces_avx512(&self, inputs: [&[f64]; 6], mode: Mode, fx: &mut [f64], fy: &mut [f64], mz: &mut [f64]) {
        self.forces_blocks(inputs, mode, fx, fy, mz)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn forces_avx2(&self, inputs: [&[f64]; 6], mode: Mode, fx: &mut [f64], fy: &mut [f64], mz: &mut [f64]) {
        self.forces_blocks(inputs, mode, fx, fy, mz)
    }

    #[inline(always)]
    fn forces_blocks(&self, inputs: [&[f64]; 6], mode: Mode, fx: &mut [f64], fy: &mut [f64], mz: &mut [f64]) {
        const B: usize = 16;
        let n = inputs[0].len();
        let mut start = 0;
        while start < n {
            let len = B.min(n - start);
            // The last block is padded with copies of its first point.
            let col = |c: &[f64]| -> Lanes<B> { std::array::from_fn(|i| c[start + if i < len { i } else { 0 }]) };
            let u = Batch { fz: col(inputs[0]), kappa: col(inputs[1]), alpha: col(inputs[2]), gamma: col(inputs[3]), vx: col(inputs[4]), pressure: col(inputs[5]) };
            let c = self.combined(&self.point(&u, mode), mode);
            fx[start..start + len].copy_from_slice(&c.fx[..len]);
            fy[start..start + len].copy_from_slice(&c.fy[..len]);
            mz[start..start + len].copy_from_slice(&c.mz[..len]);
            start += len;
        }
    }

    /// Steady-state evaluation of one point.
    pub fn evaluate(&self, u: &MfInput, mode: Mode) -> MfOutput {
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has the feature evaluate_fma is compiled for.
            return unsafe { self.evaluate_fma(u, mode) };
        }
        self.evaluate_one(u, mode)
    }

    /// The same with hardware fused multiply-add for the polynomials of fastmath.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    unsafe fn evaluate_fma(&self, u: &MfInput, mode: Mode) -> MfOutput {
        self.evaluate_one(u, mode)
    }

    #[inline(always)]
    fn evaluate_one(&self, u: &MfInput, mode: Mode) -> MfOutput {
        let p = &self.p;
        let x = self.point(&Batch::from(u), mode);
        let r0 = p.unloaded_radius;
        let c = self.combined(&x, mode);
        let [fx, fy, mz, trail, mzr, mux, muy, kya, kxk] = [c.fx, c.fy, c.mz, c.trail, c.mzr, c.mux, c.muy, c.kya, c.kxk].map(|v| v[0]);
        let (g, dfz, dpi) = (x.gamma[0], x.dfz[0], x.dpi[0]);

        // Overturning couple (A49 of the MF 6.1 manual).
        let f0 = p.fnomin;
        let fzx = if x.fz[0] < p.fzmin { x.fz[0] * (x.fz[0] / p.fzmin).powi(2) } else { x.fz[0] };
        let mx = r0 * fzx * p.lmx
            * (p.qsx1 * p.lvmx - p.qsx2 * g * (1.0 + p.ppmx1 * dpi) + p.qsx3 * fy / f0
                + p.qsx4 * (p.qsx5 * (p.qsx6 * fzx / f0).powi(2).fast_atan()).fast_cos() * (p.qsx7 * g + p.qsx8 * (p.qsx9 * fy / f0).fast_atan()).fast_sin()
                + p.qsx10 * (p.qsx11 * fzx / f0).fast_atan() * g)
            + r0 * p.lmx * (fy * (p.qsx13 + p.qsx14 * g.abs()) - fzx * p.qsx12 * g * g.abs());

        // Rolling resistance moment (A48), reduced through zero speed.
        let fzy = if x.fz_user[0] < p.fzmin { x.fz_user[0] * x.fz_user[0] / p.fzmin } else { x.fz_user[0] };
        let vr = x.vx[0] / p.longvl;
        let mut my = -r0 * f0 * p.lmy
            * (p.qsy1 + p.qsy2 * fx / f0 + p.qsy3 * vr.abs() + p.qsy4 * vr.powi(4) + (p.qsy5 + p.qsy6 * fzy / f0) * g * g)
            * ((fzy / f0).powf(p.qsy7) * (x.p[0] / p.nompres).powf(p.qsy8));
        if x.vx[0] < 0.0 {
            my = -my;
        }
        let high = p.vxlow / x.vx[0].abs() - 1.0;
        let low = -1.0 - p.vxlow - high;
        let k = x.kappa_user[0];
        if k >= low && k <= high {
            my *= ((PI / 2.0) * (k + 1.0) / (high + 1.0)).fast_sin();
        }
        if k < low {
            my = -my;
        }
        if x.vx[0] == 0.0 {
            my = 0.0;
        }

        // Radii, deflection, contact patch, carcass stiffness, relaxation.
        let (re, r_omega, omega) = self.rolling(&x, u.omega);
        let (rho, rl) = self.deflection(&x, omega, r_omega, fx, fy);
        // On a motorcycle crown the wheel centre stands at r cos(gamma) + y sin(gamma)
        // above the contact point (y, r of the contour), not at R0.
        let (contact_y, r_contact) = self.contour(x.gamma[0]);
        let rl = if p.mc_contour_a > 0.0 { rl + r_contact * x.gamma[0].fast_cos() + contact_y * x.gamma[0].fast_sin() - r0 } else { rl };
        let cz = x.fz[0] / rho;
        let ncz = p.vertical_stiffness * (1.0 + p.pfz1 * dpi);
        let fz_patch = x.fz_user[0].min((r0 - p.rim_radius - p.bottom_offst) * ncz).max(0.0);
        let q = fz_patch / (ncz * r0);
        let a = r0 * (p.q_ra2 * q + p.q_ra1 * q.sqrt());
        let b = p.width * (p.q_rb2 * q + p.q_rb1 * q.cbrt());
        let cx = p.longitudinal_stiffness * (1.0 + p.pcfx1 * dfz + p.pcfx2 * dfz * dfz) * (1.0 + p.pcfx3 * dpi);
        let cy = p.lateral_stiffness * (1.0 + p.pcfy1 * dfz + p.pcfy2 * dfz * dfz) * (1.0 + p.pcfy3 * dpi);
        MfOutput {
            fx,
            fy,
            fz: x.fz_user[0],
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
            muy,
            cx,
            cy,
            cz,
            kya,
            kxk,
            sigma_x: (kxk / cx).abs(),
            sigma_y: (kya / cy).abs(),
            contact_y,
            clamped: x.clamped[0],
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
            let wx = if sigma_x > 0.0 { (-s / sigma_x).fast_exp() } else { 0.0 };
            let wy = if sigma_y > 0.0 { (-s / sigma_y).fast_exp() } else { 0.0 };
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
        let at = |k: f64, a: f64| mf.evaluate(&MfInput { kappa: k, alpha: a, ..MfInput::at(3000.0, 20.0, 2.2e5) }, mode);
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
        let u0 = MfInput::at(1000.0, 10.0, 2e5);
        r.advance(&u0, 0.01, 0.3, 0.3);
        let u = MfInput { alpha: 0.1, ..u0 };
        // After travelling one relaxation length the lag is e^-1 of the step.
        for _ in 0..3 {
            r.advance(&u, 0.01, 0.3, 0.3);
        }
        assert!((r.alpha - 0.1 * (1.0 - (-1.0f64).fast_exp())).abs() < 1e-12);
    }

    #[test]
    fn free_rolling_vertical_force_is_the_load_that_gives_its_deflection() {
        // Fz -> (evaluate, free rolling) -> deflection and spin -> Fz: with the
        // spin given, and with the spin solved for (None), the same load.
        let mut mf = tire();
        mf.params_mut().q_fz2 = 10.0;
        mf.params_mut().q_v1 = 7e-4;
        mf.params_mut().q_v2 = 0.04;
        let mode = Mode { limits: false, alpha_star: false };
        for (fz, vx, kappa) in [(1500.0, 30.0, 0.0), (3000.0, 50.0, 0.08), (4500.0, 15.0, -0.1)] {
            let u = MfInput { kappa, ..MfInput::at(fz, vx, 2.0e5) };
            let o = mf.evaluate(&u, mode);
            let r_omega = 0.3 * (1.0 + 7e-4 * (o.omega * 0.3 / mf.params().longvl).powi(2));
            let given = mf.vertical_force(&MfInput { omega: Some(o.omega), ..u }, r_omega - o.rl, 0.0, 0.0);
            let free = mf.vertical_force(&u, r_omega - o.rl, 0.0, 0.0);
            assert!((given / fz - 1.0).abs() < 1e-9, "{given} vs {fz}");
            assert!((free / given - 1.0).abs() < 1e-9, "{free} vs {given}");
        }
    }

    #[test]
    fn the_normal_load_is_spring_plus_damper_and_never_pulls() {
        let mut mf = tire();
        mf.params_mut().vertical_damping = 500.0;
        let u = MfInput::at(0.0, 20.0, 2.2e5);
        let spring = mf.vertical_force(&u, 0.01, 0.0, 0.0);
        assert!(spring > 0.0);
        assert_eq!(mf.normal_load(&u, 0.01, 0.0, 0.0, 0.0), spring);
        assert!((mf.normal_load(&u, 0.01, 0.4, 0.0, 0.0) - (spring + 200.0)).abs() < 1e-9);
        // Unloading fast: the damper would pull; the road cannot.
        assert_eq!(mf.normal_load(&u, 0.01, -1e4, 0.0, 0.0), 0.0);
        assert_eq!(mf.normal_load(&u, -0.002, 3.0, 0.0, 0.0), 0.0);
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
        assert!((y - 0.1 * g.fast_sin()).abs() < 1e-12);
        assert!((r * g.fast_cos() + y * g.fast_sin() - (0.2 * g.fast_cos() + 0.1)).abs() < 1e-12);
    }

    /// MFeval's outputs (tests/data/mfeval, made as its README says) and the
    /// MfOutput field each is compared with; `2a`, `2b` are full lengths.
    const MFEVAL_COLUMNS: [&str; 23] = [
        "Fx", "Fy", "Fz", "Mx", "My", "Mz", "Re", "rho", "2a", "t", "mux", "muy", "omega", "Rl", "2b", "Mzr", "Cx",
        "Cy", "Cz", "Kya", "sigmax", "sigmay", "Kxk",
    ];

    fn mfeval_column(o: &MfOutput, name: &str) -> f64 {
        match name {
            "Fx" => o.fx, "Fy" => o.fy, "Fz" => o.fz, "Mx" => o.mx, "My" => o.my, "Mz" => o.mz, "Re" => o.re,
            "rho" => o.rho, "2a" => 2.0 * o.a, "t" => o.trail, "mux" => o.mux, "muy" => o.muy, "omega" => o.omega,
            "Rl" => o.rl, "2b" => 2.0 * o.b, "Mzr" => o.mzr, "Cx" => o.cx, "Cy" => o.cy, "Cz" => o.cz,
            "Kya" => o.kya, "sigmax" => o.sigma_x, "sigmay" => o.sigma_y, "Kxk" => o.kxk,
            _ => unreachable!("{name}"),
        }
    }

    /// The MF 6.1 / 6.2 sample file as MfParams (written from the .tir by
    /// tests/data/mfeval/make_params_json.py).
    fn mfeval_tire(version: &str) -> MagicFormula {
        let json = match version {
            "61" => include_str!("../../../../tests/data/mfeval/MagicFormula61_Parameters.json"),
            _ => include_str!("../../../../tests/data/mfeval/MagicFormula62_Parameters.json"),
        };
        MagicFormula::new(MfParams::from_json(json).unwrap()).unwrap()
    }

    /// The MFeval files and use modes the tests compare against.
    const MFEVAL_CASES: [(&str, u32); 4] = [("61", 111), ("61", 121), ("62", 111), ("62", 121)];

    /// The sample tire, MFeval's table and the mode (limits on, alpha* in use mode 121) of one case.
    fn mfeval_case(version: &str, mode: u32) -> (MagicFormula, std::collections::HashMap<String, Vec<f64>>, Mode) {
        (mfeval_tire(version), mfeval_table(version, mode), Mode { limits: true, alpha_star: mode == 121 })
    }

    /// The columns of a reference table by name, one Vec per column.
    fn mfeval_table(version: &str, mode: u32) -> std::collections::HashMap<String, Vec<f64>> {
        let text = match (version, mode) {
            ("61", 111) => include_str!("../../../../tests/data/mfeval/MagicFormula61_Parameters_mode111.csv"),
            ("61", _) => include_str!("../../../../tests/data/mfeval/MagicFormula61_Parameters_mode121.csv"),
            ("62", 111) => include_str!("../../../../tests/data/mfeval/MagicFormula62_Parameters_mode111.csv"),
            _ => include_str!("../../../../tests/data/mfeval/MagicFormula62_Parameters_mode121.csv"),
        };
        let mut lines = text.lines();
        let names: Vec<&str> = lines.next().unwrap().split(',').collect();
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        for line in lines.filter(|l| !l.trim().is_empty()) {
            for (c, v) in cols.iter_mut().zip(line.split(',')) {
                c.push(v.trim().parse().unwrap());
            }
        }
        names.into_iter().map(String::from).zip(cols).collect()
    }

    /// The worst error over the 335 rows of MFeval's table, the way
    /// tests/verification/test_magic_formula.py measures it: relative to
    /// max(|reference|, 1e-3 of the column's largest |value|); for MF 6.2's rho,
    /// Rl and Cz (solved for, MFeval's secant stopping at |dFz| < 1e-6 FNOMIN)
    /// as a share of that tolerance, 1e-6 FNOMIN / Cz. Rows where MFeval's Rl
    /// diverged (MF 6.2 at Fz = 2 FZMAX) are left out. Returns (worst of the
    /// others, worst of the solved share), each with its column name.
    fn mfeval_errors(version: &str, mode: u32) -> ((f64, &'static str), (f64, &'static str)) {
        let (mf, t, m) = mfeval_case(version, mode);
        let n = t["Fz_in"].len();
        assert_eq!(n, 335);
        let outs: Vec<MfOutput> = (0..n)
            .map(|i| {
                let u = MfInput {
                    fz: t["Fz_in"][i], kappa: t["kappa_in"][i], alpha: t["alpha_in"][i], gamma: t["gamma_in"][i],
                    vx: t["Vx_in"][i], pressure: t["p_in"][i], omega: None,
                };
                mf.evaluate(&u, m)
            })
            .collect();
        let keep: Vec<bool> = t["Rl"].iter().map(|r| r.is_finite() && *r < 1.0).collect();
        let fnomin = mf.params().fnomin;
        let (mut worst, mut worst_solved) = ((0.0f64, ""), (0.0f64, ""));
        for name in MFEVAL_COLUMNS {
            let r = &t[name];
            let rmax = (0..n).filter(|&i| keep[i]).map(|i| r[i].abs()).fold(0.0, f64::max);
            for i in (0..n).filter(|&i| keep[i]) {
                let o = mfeval_column(&outs[i], name);
                if version == "62" && matches!(name, "rho" | "Rl" | "Cz") {
                    let tol = 1e-6 * fnomin / t["Cz"][i];
                    let scale = if name == "Cz" { tol * r[i].abs().max(1e-12) / t["rho"][i] } else { tol };
                    let e = (o - r[i]).abs() / scale;
                    assert!(!e.is_nan() || o == r[i], "{name} row {i}: {o} vs {}", r[i]);
                    if e > worst_solved.0 {
                        worst_solved = (e, name);
                    }
                } else {
                    let e = (o - r[i]).abs() / r[i].abs().max(1e-3 * rmax + 1e-12);
                    assert!(!e.is_nan(), "{name} row {i}: {o} vs {}", r[i]);
                    if e > worst.0 {
                        worst = (e, name);
                    }
                }
            }
        }
        (worst, worst_solved)
    }

    #[test]
    fn agrees_with_mfeval_on_mf61_and_mf62_without_and_with_alpha_star() {
        // Every column MFeval has in common with the core, 335 points per file
        // and use mode (pure, combined, camber, pressure, load, speed, edges);
        // the limit of the Python suite, 1e-6 (measured there ~1e-12).
        for (version, mode) in MFEVAL_CASES {
            let ((e, col), (es, cols)) = mfeval_errors(version, mode);
            println!("MF {version} mode {mode}: worst {e:.1e} ({col}), solved {es:.2} ({cols})");
            assert!(e < 1e-6, "MF {version} mode {mode}: {col} off by {e:.2e}");
            assert!(es < 1.0, "MF {version} mode {mode}: {cols} at {es:.2} of MFeval's tolerance");
        }
    }

    /// The MFeval rows as inputs (free rolling, omega not given).
    fn mfeval_inputs(t: &std::collections::HashMap<String, Vec<f64>>) -> Vec<MfInput> {
        (0..t["Fz_in"].len())
            .map(|i| MfInput {
                fz: t["Fz_in"][i], kappa: t["kappa_in"][i], alpha: t["alpha_in"][i], gamma: t["gamma_in"][i],
                vx: t["Vx_in"][i], pressure: t["p_in"][i], omega: None,
            })
            .collect()
    }

    /// The error of `o` against MFeval's column `r`, as in `mfeval_errors`.
    fn mfeval_worst(o: &[f64], r: &[f64]) -> f64 {
        let rmax = r.iter().map(|v| v.abs()).fold(0.0, f64::max);
        o.iter().zip(r).map(|(o, r)| (o - r).abs() / r.abs().max(1e-3 * rmax + 1e-12)).fold(0.0, f64::max)
    }

    #[test]
    fn the_fast_paths_give_mfevals_forces() {
        // `forces` (one point) and `forces_batch` (blocks of 16, the last of
        // the 335 padded) against MFeval's Fx, Fy, Mz: the same tolerance.
        for (version, mode) in MFEVAL_CASES {
            let (mf, t, m) = mfeval_case(version, mode);
            let us = mfeval_inputs(&t);
            let one: Vec<(f64, f64, f64)> = us.iter().map(|u| mf.forces(u, m)).collect();
            let n = us.len();
            let (mut fx, mut fy, mut mz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let cols = ["Fz_in", "kappa_in", "alpha_in", "gamma_in", "Vx_in", "p_in"].map(|c| t[c].as_slice());
            mf.forces_batch(cols, m, &mut fx, &mut fy, &mut mz);
            for (name, batch, single) in [
                ("Fx", &fx, one.iter().map(|f| f.0).collect::<Vec<_>>()),
                ("Fy", &fy, one.iter().map(|f| f.1).collect()),
                ("Mz", &mz, one.iter().map(|f| f.2).collect()),
            ] {
                let (eb, es) = (mfeval_worst(batch, &t[name]), mfeval_worst(&single, &t[name]));
                assert!(eb < 1e-6 && es < 1e-6, "MF {version} mode {mode} {name}: batch {eb:.1e}, one {es:.1e}");
            }
        }
    }

    #[test]
    fn spin_radius_and_stiffnesses_of_the_parts_are_mfevals() {
        // `spin` (Re and omega of a wheel at its slip ratio), `effective_radius`
        // (Re at MFeval's omega) and `slip_stiffnesses` (Kxk, Kya at the row's
        // load, camber and pressure: they do not depend on the slips) against
        // MFeval's columns, on the rows inside the file's load range.
        for (version, mode) in MFEVAL_CASES {
            let (mf, t, m) = mfeval_case(version, mode);
            let rows: Vec<usize> = (0..335).filter(|&i| t["Fz_in"][i] > 0.0 && t["Fz_in"][i] <= mf.params().fzmax).collect();
            let us = mfeval_inputs(&t);
            let col = |f: &dyn Fn(&MfInput) -> f64| rows.iter().map(|&i| f(&us[i])).collect::<Vec<f64>>();
            let refs = |c: &str| rows.iter().map(|&i| t[c][i]).collect::<Vec<f64>>();
            let spin = |u: &MfInput| mf.spin(u.fz, u.vx, u.kappa, u.pressure, m);
            let omega_ref = refs("omega");
            let by_omega: Vec<f64> =
                rows.iter().zip(&omega_ref).map(|(&i, &w)| mf.effective_radius(us[i].fz, us[i].pressure, w)).collect();
            for (name, o) in [
                ("Re", col(&|u| spin(u).0)),
                ("omega", col(&|u| spin(u).1)),
                ("Re", by_omega),
                ("Kxk", col(&|u| mf.slip_stiffnesses(u, m).0)),
                ("Kya", col(&|u| mf.slip_stiffnesses(u, m).1)),
            ] {
                let e = mfeval_worst(&o, &refs(name));
                assert!(e < 1e-6, "MF {version} mode {mode} {name}: {e:.1e}");
            }
        }
    }

    #[test]
    fn the_load_of_mfevals_deflection_is_its_load() {
        // Fz from MFeval's deflection R_omega - Rl, with its omega, Fx, Fy, the
        // row's camber and pressure, given the spin and free rolling, returns
        // the row's load: to round-off for MF 6.1 (closed form), to MFeval's
        // secant tolerance (1e-6 FNOMIN) for MF 6.2.
        for (version, tol) in [("61", 1e-9), ("62", 1e-6)] {
            let mf = mfeval_tire(version);
            let p = mf.params().clone();
            let t = mfeval_table(version, 111);
            let us = mfeval_inputs(&t);
            let (r0, mut worst) = (p.unloaded_radius, 0.0f64);
            for i in (0..335).filter(|&i| t["Fz_in"][i] > 0.0 && t["Fz_in"][i] <= p.fzmax && t["Vx_in"][i] >= p.vxlow) {
                let w = t["omega"][i];
                let r_omega = r0 * (p.q_re0 + p.q_v1 * (w * r0 / p.longvl).powi(2));
                let d = r_omega - t["Rl"][i];
                let given = mf.vertical_force(&MfInput { omega: Some(w), ..us[i] }, d, t["Fx"][i], t["Fy"][i]);
                let free = mf.vertical_force(&us[i], d, t["Fx"][i], t["Fy"][i]);
                for fz in [given, free] {
                    worst = worst.max((fz - t["Fz"][i]).abs() / p.fnomin);
                }
            }
            println!("MF {version}: Fz(deflection) {worst:.1e} of FNOMIN");
            assert!(worst < tol, "MF {version}: {worst:.1e} of FNOMIN");
        }
    }

    #[test]
    fn at_zero_load_the_loaded_radius_is_the_free_radius() {
        // With no load there is no deflection: Rl is the free radius at the
        // wheel's spin, R_omega = R0 (Q_RE0 + Q_V1 (omega R0 / V0)^2), for MF
        // 6.1 (closed form) and MF 6.2 (the root of Fz(Rl) = 0 is at R_omega,
        // an end of its bracket), and rho is MFeval's placeholder 1e-6 m. The
        // main MFeval test cannot see this row for MF 6.2: it measures Rl and
        // rho there in MFeval's secant tolerance 1e-6 FNOMIN / Cz, and Cz = 0.
        // MFeval's row at Fz = 0 (16.6 m/s, kappa 0.1, alpha 0.1): Rl within
        // 1e-6 (its secant stops 6.4e-9 m short of R_omega for MF 6.2); the
        // same by hand at other speeds and slips, to round-off (1e-12).
        for (version, mode) in MFEVAL_CASES {
            let (mf, t, m) = mfeval_case(version, mode);
            let p = mf.params().clone();
            let r0 = p.unloaded_radius;
            let free_radius = |w: f64| r0 * (p.q_re0 + p.q_v1 * (w * r0 / p.longvl).powi(2));
            let us = mfeval_inputs(&t);
            let rows: Vec<usize> = (0..335).filter(|&i| t["Fz_in"][i] == 0.0).collect();
            assert!(!rows.is_empty());
            for &i in &rows {
                let o = mf.evaluate(&us[i], m);
                let e = (o.rl - t["Rl"][i]).abs() / t["Rl"][i];
                assert!(e < 1e-6, "MF {version} mode {mode} row {i}: Rl {} vs MFeval {} ({e:.1e})", o.rl, t["Rl"][i]);
                assert!((o.rho - t["rho"][i]).abs() <= 1e-12 * t["rho"][i], "MF {version} row {i}: rho {}", o.rho);
            }
            for (vx, kappa, alpha) in [(5.0, 0.0, 0.0), (16.6, 0.1, 0.1), (30.0, -0.05, 0.02)] {
                let u = MfInput { kappa, alpha, ..MfInput::at(0.0, vx, 2.6e5) };
                let o = mf.evaluate(&u, m);
                let ro = free_radius(o.omega);
                assert!((o.rl - ro).abs() <= 1e-12 * ro, "MF {version} at {vx} m/s: Rl {} vs R_omega {ro}", o.rl);
                assert_eq!(o.rho, 1e-6, "MF {version} at {vx} m/s");
            }
        }
    }

    #[test]
    fn relaxation_lags_each_slip_by_its_own_length() {
        // From rest at zero slip, a step to kappa = 0.05, alpha = -0.1 at
        // |Vx| = 10 m/s (backwards), dt = 0.01 s: after n steps of 0.1 m the
        // lags are exp(-0.1 n / sigma), sigma_x = 0.2, sigma_y = 0.5 m; a zero
        // relaxation length follows at once.
        let mut r = Relaxation::default();
        let u0 = MfInput::at(1000.0, -10.0, 2e5);
        r.advance(&u0, 0.01, 0.2, 0.5);
        let u = MfInput { kappa: 0.05, alpha: -0.1, ..u0 };
        let mut out = u0;
        for _ in 0..4 {
            out = r.advance(&u, 0.01, 0.2, 0.5);
        }
        assert!((out.kappa - 0.05 * (1.0 - (-2.0f64).exp())).abs() < 1e-12, "{}", out.kappa);
        assert!((out.alpha + 0.1 * (1.0 - (-0.8f64).exp())).abs() < 1e-12, "{}", out.alpha);
        assert_eq!((out.fz, out.vx), (1000.0, -10.0));
        let now = r.advance(&MfInput { kappa: -0.02, alpha: 0.03, ..u0 }, 0.01, 0.0, 0.0);
        assert_eq!((now.kappa, now.alpha), (-0.02, 0.03));
    }

    #[test]
    fn a_zero_relaxation_length_follows_the_input_even_at_standstill() {
        // sigma = 0 means no lag: the contact slips are the wheel's after any
        // step, also one that travels no distance (Vx = 0, or dt = 0), where a
        // positive length holds them (exp(0) = 1).
        let mut r = Relaxation::default();
        let u0 = MfInput { kappa: 0.02, alpha: -0.01, ..MfInput::at(1000.0, 0.0, 2e5) };
        r.advance(&u0, 0.01, 0.2, 0.5);
        let u = MfInput { kappa: 0.05, alpha: 0.1, ..u0 };
        let now = r.advance(&u, 0.01, 0.0, 0.0);
        assert_eq!((now.kappa, now.alpha), (0.05, 0.1));
        let held = r.advance(&MfInput { kappa: -0.03, alpha: 0.2, ..u0 }, 0.01, 0.2, 0.5);
        assert_eq!((held.kappa, held.alpha), (0.05, 0.1));
        let now = r.advance(&MfInput { kappa: -0.03, alpha: 0.2, vx: 10.0, ..u0 }, 0.0, 0.0, 0.0);
        assert_eq!((now.kappa, now.alpha), (-0.03, 0.2));
    }

    #[test]
    fn clamped_names_each_input_outside_the_files_ranges() {
        // MF 6.1 sample: FZMAX 18000, KPU -1..1, ALP -0.96..0.96, CAM
        // -0.0873..0.105, PRES 2e5..4e5, VXLOW 1; FZMIN set to 100 N. Each
        // input just outside one end sets its bit alone, just inside or on the
        // limit none (the low-speed bit is set at |Vx| <= VXLOW).
        let mut mf = mfeval_tire("61");
        mf.params_mut().fzmin = 100.0;
        let base = MfInput { kappa: 0.1, alpha: 0.1, gamma: 0.01, ..MfInput::at(4000.0, 20.0, 2.6e5) };
        let bits = |u: MfInput| mf.evaluate(&u, Mode::default()).clamped;
        assert_eq!(bits(base), 0);
        for (u, bit) in [
            (MfInput { fz: 18001.0, ..base }, limit::FZ),
            (MfInput { fz: 99.0, ..base }, limit::FZ),
            (MfInput { kappa: 1.01, ..base }, limit::KAPPA),
            (MfInput { kappa: -1.01, ..base }, limit::KAPPA),
            (MfInput { alpha: 0.97, ..base }, limit::ALPHA),
            (MfInput { alpha: -0.97, ..base }, limit::ALPHA),
            (MfInput { gamma: 0.106, ..base }, limit::GAMMA),
            (MfInput { gamma: -0.088, ..base }, limit::GAMMA),
            (MfInput { pressure: 4.01e5, ..base }, limit::PRESSURE),
            (MfInput { pressure: 1.99e5, ..base }, limit::PRESSURE),
            (MfInput { vx: 0.99, alpha: 0.0, ..base }, limit::LOW_SPEED),
            (MfInput { vx: -0.99, alpha: 0.0, ..base }, limit::LOW_SPEED),
            (MfInput { vx: 1.0, alpha: 0.0, ..base }, limit::LOW_SPEED),
        ] {
            assert_eq!(bits(u), bit, "{u:?}");
        }
        for u in [
            MfInput { fz: 17999.0, ..base }, MfInput { fz: 101.0, ..base }, MfInput { fz: 0.0, ..base },
            MfInput { kappa: 0.99, ..base }, MfInput { kappa: -0.99, ..base }, MfInput { alpha: 0.95, ..base },
            MfInput { alpha: -0.95, ..base }, MfInput { gamma: 0.104, ..base }, MfInput { gamma: -0.087, ..base },
            MfInput { pressure: 3.99e5, ..base }, MfInput { pressure: 2.01e5, ..base }, MfInput { vx: 1.01, ..base },
            // On the limits themselves: inside.
            MfInput { fz: 18000.0, ..base }, MfInput { fz: 100.0, ..base }, MfInput { kappa: 1.0, ..base },
            MfInput { kappa: -1.0, ..base }, MfInput { alpha: 0.96, ..base }, MfInput { alpha: -0.96, ..base },
            MfInput { gamma: 0.105, ..base }, MfInput { gamma: -0.0873, ..base }, MfInput { pressure: 4e5, ..base },
            MfInput { pressure: 2e5, ..base },
        ] {
            assert_eq!(bits(u), 0, "{u:?}");
        }
    }

    #[test]
    fn lateral_scaling_factors_multiply_the_coefficients_the_book_names() {
        // MF 6.1 (Pacejka 2012 4.E21-E30): lambda_muy multiplies the friction
        // (PDY1, PDY2) and the vertical shifts (PVY1-4), lambda_Kyg the camber
        // stiffness (PKY6, PKY7) and the camber shift (PVY3, PVY4), lambda_Vy
        // PVY1, PVY2, lambda_Hy PHY1, PHY2: setting one to 0.8 gives the Fy and
        // muy of the file with those coefficients times 0.8. On MFeval's rows
        // without longitudinal slip (pure lateral, camber and load sweeps),
        // whose samples have every scaling factor 1.
        let t = mfeval_table("61", 111);
        let m = Mode { limits: true, alpha_star: false };
        let us: Vec<MfInput> = mfeval_inputs(&t).into_iter().filter(|u| u.kappa == 0.0).collect();
        assert_eq!(us.len(), 89);
        let s = 0.8;
        type Set = fn(&mut MfParams, f64);
        let cases: [(&str, Set, Set); 4] = [
            ("LMUY", |p, s| p.lmuy = s, |p, s| {
                for c in [&mut p.pdy1, &mut p.pdy2, &mut p.pvy1, &mut p.pvy2, &mut p.pvy3, &mut p.pvy4] {
                    *c *= s;
                }
            }),
            ("LKYC", |p, s| p.lkyc = s, |p, s| {
                for c in [&mut p.pky6, &mut p.pky7, &mut p.pvy3, &mut p.pvy4] {
                    *c *= s;
                }
            }),
            ("LVY", |p, s| p.lvy = s, |p, s| {
                p.pvy1 *= s;
                p.pvy2 *= s;
            }),
            ("LHY", |p, s| p.lhy = s, |p, s| {
                p.phy1 *= s;
                p.phy2 *= s;
            }),
        ];
        for (name, scale, coefficients) in cases {
            let (mut a, mut b) = (mfeval_tire("61"), mfeval_tire("61"));
            scale(a.params_mut(), s);
            coefficients(b.params_mut(), s);
            let plain = mfeval_tire("61");
            let mut moved = 0.0f64;
            for u in &us {
                let (oa, ob) = (a.evaluate(u, m), b.evaluate(u, m));
                assert!((oa.fy - ob.fy).abs() <= 1e-9 * ob.fy.abs().max(1.0), "{name} at {u:?}: {} vs {}", oa.fy, ob.fy);
                assert!((oa.muy - ob.muy).abs() <= 1e-12, "{name} at {u:?}");
                moved = moved.max((oa.fy - plain.evaluate(u, m).fy).abs());
            }
            assert!(moved > 1.0, "{name} does not change Fy ({moved} N)");
        }
    }

    #[test]
    fn every_scaling_factor_multiplies_the_coefficients_the_book_names() {
        // Each scaling factor at 0.8 (the others 1, as in MFeval's samples)
        // gives every output of the MF 6.1 file with the coefficients it
        // multiplies times 0.8 (Pacejka 2012 4.E11-E78; Mx, My and s as in
        // the MF 6.1 manual's A49, A48, A56, which MFeval follows): the 23
        // columns MFeval has (forces, moments, radii, mu, trail, Mzr,
        // stiffnesses, relaxation lengths) on its 335 rows, without and with
        // alpha*. lambda_muy also divides Bt and the QBZ9 term of Br
        // (lambda_Ky / lambda_muy, 4.E40, 4.E45): there QBZ1-3 and QBZ9 are
        // divided by 0.8. SSZ1-4, QSX12-14, QSY2, QSY5 and QSY6, zero in the
        // sample, are given values first so that LS, LMX and LMY scale all
        // they multiply. Tolerance 1e-9 of max(|value|, 1e-3 of the column's
        // largest), as in `mfeval_worst`: the two differ only in the rounding
        // of the products; each factor must move some column by more than 1e-3.
        let base = || {
            let mut mf = mfeval_tire("61");
            let p = mf.params_mut();
            (p.ssz1, p.ssz2, p.ssz3, p.ssz4) = (0.01, 0.04, 0.1, -0.05);
            (p.qsx12, p.qsx13, p.qsx14) = (0.2, 0.01, 0.05);
            (p.qsy2, p.qsy5, p.qsy6) = (0.01, 0.001, 0.002);
            mf
        };
        type Field = fn(&mut MfParams) -> &mut f64;
        type Fields = fn(&mut MfParams) -> Vec<&mut f64>;
        let s = 0.8;
        // (factor, the coefficients it multiplies, those it divides)
        let cases: [(&str, Field, Fields, Fields); 23] = [
            ("LCX", |p| &mut p.lcx, |p| vec![&mut p.pcx1], |_| vec![]),
            ("LMUX", |p| &mut p.lmux, |p| vec![&mut p.pdx1, &mut p.pdx2, &mut p.pvx1, &mut p.pvx2], |_| vec![]),
            ("LEX", |p| &mut p.lex, |p| vec![&mut p.pex1, &mut p.pex2, &mut p.pex3], |_| vec![]),
            ("LKX", |p| &mut p.lkx, |p| vec![&mut p.pkx1, &mut p.pkx2], |_| vec![]),
            ("LHX", |p| &mut p.lhx, |p| vec![&mut p.phx1, &mut p.phx2], |_| vec![]),
            ("LVX", |p| &mut p.lvx, |p| vec![&mut p.pvx1, &mut p.pvx2], |_| vec![]),
            ("LCY", |p| &mut p.lcy, |p| vec![&mut p.pcy1], |_| vec![]),
            ("LMUY", |p| &mut p.lmuy, |p| vec![
                &mut p.pdy1, &mut p.pdy2, &mut p.pvy1, &mut p.pvy2, &mut p.pvy3, &mut p.pvy4, &mut p.qdz6, &mut p.qdz7,
                &mut p.qdz8, &mut p.qdz9, &mut p.qdz10, &mut p.qdz11,
            ], |p| vec![&mut p.qbz1, &mut p.qbz2, &mut p.qbz3, &mut p.qbz9]),
            ("LEY", |p| &mut p.ley, |p| vec![&mut p.pey1, &mut p.pey2], |_| vec![]),
            ("LKY", |p| &mut p.lky, |p| vec![&mut p.pky1, &mut p.qbz1, &mut p.qbz2, &mut p.qbz3, &mut p.qbz9], |_| vec![]),
            ("LKYC", |p| &mut p.lkyc, |p| vec![&mut p.pky6, &mut p.pky7, &mut p.pvy3, &mut p.pvy4], |_| vec![]),
            ("LHY", |p| &mut p.lhy, |p| vec![&mut p.phy1, &mut p.phy2], |_| vec![]),
            ("LVY", |p| &mut p.lvy, |p| vec![&mut p.pvy1, &mut p.pvy2], |_| vec![]),
            ("LTR", |p| &mut p.ltr, |p| vec![&mut p.qdz1, &mut p.qdz2], |_| vec![]),
            ("LRES", |p| &mut p.lres, |p| vec![&mut p.qdz6, &mut p.qdz7], |_| vec![]),
            ("LKZC", |p| &mut p.lkzc, |p| vec![&mut p.qdz8, &mut p.qdz9, &mut p.qdz10, &mut p.qdz11], |_| vec![]),
            ("LS", |p| &mut p.ls, |p| vec![&mut p.ssz1, &mut p.ssz2, &mut p.ssz3, &mut p.ssz4], |_| vec![]),
            ("LXAL", |p| &mut p.lxal, |p| vec![&mut p.rbx1, &mut p.rbx3], |_| vec![]),
            ("LYKA", |p| &mut p.lyka, |p| vec![&mut p.rby1, &mut p.rby4], |_| vec![]),
            ("LVYKA", |p| &mut p.lvyka, |p| vec![&mut p.rvy1, &mut p.rvy2, &mut p.rvy3], |_| vec![]),
            ("LMX", |p| &mut p.lmx, |p| vec![
                &mut p.qsx1, &mut p.qsx2, &mut p.qsx3, &mut p.qsx4, &mut p.qsx10, &mut p.qsx12, &mut p.qsx13, &mut p.qsx14,
            ], |_| vec![]),
            ("LVMX", |p| &mut p.lvmx, |p| vec![&mut p.qsx1], |_| vec![]),
            ("LMY", |p| &mut p.lmy, |p| vec![&mut p.qsy1, &mut p.qsy2, &mut p.qsy3, &mut p.qsy4, &mut p.qsy5, &mut p.qsy6], |_| vec![]),
        ];
        let t = mfeval_table("61", 111);
        let us = mfeval_inputs(&t);
        let plain = base();
        for (name, factor, times, over) in cases {
            let (mut a, mut b) = (base(), base());
            *factor(a.params_mut()) = s;
            times(b.params_mut()).into_iter().for_each(|c| *c *= s);
            over(b.params_mut()).into_iter().for_each(|c| *c /= s);
            for alpha_star in [false, true] {
                let m = Mode { limits: true, alpha_star };
                let eval = |mf: &MagicFormula| us.iter().map(|u| mf.evaluate(u, m)).collect::<Vec<_>>();
                let (oa, ob, o0) = (eval(&a), eval(&b), eval(&plain));
                let mut moved = 0.0f64;
                for col in MFEVAL_COLUMNS {
                    let column = |o: &[MfOutput]| o.iter().map(|o| mfeval_column(o, col)).collect::<Vec<f64>>();
                    let (ca, cb, c0) = (column(&oa), column(&ob), column(&o0));
                    let e = mfeval_worst(&ca, &cb);
                    assert!(e < 1e-9, "{name} (alpha* {alpha_star}): {col} off by {e:.1e}");
                    moved = moved.max(mfeval_worst(&c0, &cb));
                }
                assert!(moved > 1e-3, "{name} (alpha* {alpha_star}) moves no output ({moved:.1e})");
            }
        }
    }

    #[test]
    fn the_output_array_is_in_the_order_of_its_names() {
        // `as_array` (the rows of the bindings) against the fields by NAMES,
        // bit for bit, at a point of the MF 6.1 sample (with a crown contour,
        // so that contact_y too is non-zero) where no field is zero.
        let mut mf = mfeval_tire("61");
        mf.params_mut().mc_contour_a = 1.0;
        mf.params_mut().mc_contour_b = 0.5;
        let u = MfInput { kappa: 0.05, alpha: 0.1, gamma: 0.03, ..MfInput::at(4000.0, 16.6, 2.6e5) };
        let o = mf.evaluate(&u, Mode::default());
        let a = o.as_array();
        for (name, v) in MfOutput::NAMES.iter().zip(a) {
            let field = match *name {
                "Fx" => o.fx, "Fy" => o.fy, "Fz" => o.fz, "Mx" => o.mx, "My" => o.my, "Mz" => o.mz, "Re" => o.re,
                "rho" => o.rho, "Rl" => o.rl, "omega" => o.omega, "a" => o.a, "b" => o.b, "trail" => o.trail,
                "Mzr" => o.mzr, "mux" => o.mux, "muy" => o.muy, "Cx" => o.cx, "Cy" => o.cy, "Cz" => o.cz,
                "Kya" => o.kya, "Kxk" => o.kxk, "sigma_x" => o.sigma_x, "sigma_y" => o.sigma_y,
                "contact_y" => o.contact_y,
                _ => unreachable!("{name}"),
            };
            assert_eq!(v.to_bits(), field.to_bits(), "{name}");
            assert!(v != 0.0 && v.is_finite(), "{name} = {v}");
        }
    }

    #[test]
    fn rolling_resistance_is_a48_with_the_terms_the_sample_leaves_out() {
        // My by the MF 6.1 manual's A48 by hand (MFeval's form),
        // -R0 FNOMIN LMY (QSY1 + QSY2 Fx/FNOMIN + QSY3 |Vx/V0| + QSY4 (Vx/V0)^4
        // + (QSY5 + QSY6 Fz/FNOMIN) gamma^2) (Fz/FNOMIN)^QSY7 (p/NOMPRES)^QSY8,
        // with QSY2, QSY5, QSY6 (zero in the sample) given values and FZMIN
        // 500 N (Fz^2/FZMIN below it), and MFeval's reductions: the sign
        // turned backwards, times sin(pi/2 (kappa + 1) / (high + 1)) for
        // -1 - VXLOW - high <= kappa <= high = VXLOW/|Vx| - 1, the sign turned
        // again below that range, 0 at standstill. On MFeval's 335 rows and
        // points in each of those cases (kappa at the lower end of the range
        // itself: -1.5 at 2 m/s), Fx from `evaluate` (which does not read
        // QSY); 1e-12 relative: the same operations, round-off and the fast
        // sine's few ulp.
        let mut mf = mfeval_tire("61");
        {
            let p = mf.params_mut();
            (p.qsy2, p.qsy5, p.qsy6, p.fzmin) = (0.01, 0.05, 0.1, 500.0);
        }
        let p = mf.params().clone();
        let (r0, f0) = (p.unloaded_radius, p.fnomin);
        let a48 = |u: &MfInput, fx: f64| {
            let g = u.gamma.clamp(p.cammin, p.cammax);
            let pr = u.pressure.clamp(p.presmin, p.presmax);
            let fz = if u.fz < p.fzmin { u.fz * u.fz / p.fzmin } else { u.fz };
            let vr = u.vx / p.longvl;
            let mut my = -r0 * f0 * p.lmy
                * (p.qsy1 + p.qsy2 * fx / f0 + p.qsy3 * vr.abs() + p.qsy4 * vr.powi(4) + (p.qsy5 + p.qsy6 * fz / f0) * g * g)
                * (fz / f0).powf(p.qsy7)
                * (pr / p.nompres).powf(p.qsy8);
            if u.vx < 0.0 {
                my = -my;
            }
            let high = p.vxlow / u.vx.abs() - 1.0;
            let low = -1.0 - p.vxlow - high;
            if u.kappa >= low && u.kappa <= high {
                my *= (0.5 * PI * (u.kappa + 1.0) / (high + 1.0)).sin();
            }
            if u.kappa < low {
                my = -my;
            }
            if u.vx == 0.0 { 0.0 } else { my }
        };
        let t = mfeval_table("61", 111);
        let mut us = mfeval_inputs(&t);
        let at = |fz: f64, vx: f64, kappa: f64| MfInput { kappa, gamma: 0.05, ..MfInput::at(fz, vx, 2.6e5) };
        us.extend([
            at(4000.0, 0.5, -0.9), at(4000.0, 0.5, -0.3), at(300.0, 0.5, 0.4), at(4000.0, 0.5, 0.9),
            at(4000.0, 2.0, -1.5), at(4000.0, 2.0, -1.6), at(4000.0, 16.6, -1.2), at(4000.0, -5.0, 0.1),
            at(4000.0, -0.5, 0.2), at(4000.0, 0.0, 0.1),
        ]);
        assert!(us.iter().any(|u| u.fz > 0.0 && u.fz < p.fzmin));
        for u in &us {
            let o = mf.evaluate(u, Mode { limits: true, alpha_star: false });
            let my = a48(u, o.fx);
            assert!((o.my - my).abs() <= 1e-12 * my.abs().max(1e-6), "{u:?}: {} vs {my}", o.my);
        }
    }

    #[test]
    fn the_overturning_and_fx_arm_terms_the_sample_leaves_out_are_a49s_and_a56s() {
        // QSX12-14 and SSZ1-4 are zero in the MFeval samples: given values,
        // Mx gains R0 LMX (Fy (QSX13 + QSX14 |gamma|) - Fz QSX12 gamma |gamma|)
        // (A49; Fz as Fz (Fz/FZMIN)^2 below FZMIN, here 500 N) and Mz gains
        // s Fx, s = R0 (SSZ1 + SSZ2 Fy/FNOMIN + (SSZ3 + SSZ4 dfz) gamma) LS
        // (A56, as MFeval), Fx and Fy being the same (these coefficients
        // enter no force), on MFeval's 335 rows; 1e-9 of max(|M|, 1 N m):
        // round-off of moments up to ~1e3 N m.
        let mut plain = mfeval_tire("61");
        plain.params_mut().fzmin = 500.0;
        let mut full = plain.clone();
        {
            let p = full.params_mut();
            (p.qsx12, p.qsx13, p.qsx14) = (0.2, 0.01, 0.05);
            (p.ssz1, p.ssz2, p.ssz3, p.ssz4) = (0.01, 0.04, 0.1, -0.05);
        }
        let p = full.params().clone();
        let (r0, f0) = (p.unloaded_radius, p.fnomin * p.lfzo);
        let t = mfeval_table("61", 121);
        let m = Mode { limits: true, alpha_star: true };
        let (mut mx_moved, mut mz_moved) = (0.0f64, 0.0f64);
        for u in mfeval_inputs(&t) {
            let (o, o0) = (full.evaluate(&u, m), plain.evaluate(&u, m));
            assert_eq!((o.fx, o.fy), (o0.fx, o0.fy));
            let g = u.gamma.clamp(p.cammin, p.cammax);
            let fz = u.fz.max(0.0).min(p.fzmax);
            let fzx = if fz < p.fzmin { fz * (fz / p.fzmin).powi(2) } else { fz };
            let dmx = r0 * p.lmx * (o.fy * (p.qsx13 + p.qsx14 * g.abs()) - fzx * p.qsx12 * g * g.abs());
            let s = r0 * (p.ssz1 + p.ssz2 * o.fy / p.fnomin + (p.ssz3 + p.ssz4 * (fz - f0) / f0) * g) * p.ls;
            assert!((o.mx - o0.mx - dmx).abs() <= 1e-9 * o.mx.abs().max(1.0), "{u:?}: Mx {} vs {}", o.mx - o0.mx, dmx);
            assert!((o.mz - o0.mz - s * o.fx).abs() <= 1e-9 * o.mz.abs().max(1.0), "{u:?}: Mz {} vs {}", o.mz - o0.mz, s * o.fx);
            (mx_moved, mz_moved) = (mx_moved.max(dmx.abs()), mz_moved.max((s * o.fx).abs()));
        }
        assert!(mx_moved > 10.0 && mz_moved > 10.0, "{mx_moved} {mz_moved}");
    }

    #[test]
    fn lfzo_scales_the_nominal_load_of_kya_and_the_trail() {
        // LFZO = 0.8 (a new tire: Fz0' is computed once): at zero slip and
        // camber, NOMPRES and 16.6 m/s, Kya is PKY1 Fz0' sin(PKY4
        // atan(Fz / (PKY2 Fz0'))) LKY (4.E25) and the trail Dt cos(Ct
        // atan(Bt SHt - Et (Bt SHt - atan(Bt SHt)))) cos'alpha LFZO (4.E40-E43,
        // 4.E73 at alpha_t = SHt; times LFZO as in MFeval), Fz0' = LFZO FNOMIN,
        // dfz = (Fz - Fz0') / Fz0', by hand; 1e-12 relative (the fast
        // functions are a few ulp from std's).
        let mut p = mfeval_tire("61").params().clone();
        p.lfzo = 0.8;
        let mf = MagicFormula::new(p.clone()).unwrap();
        let f0 = p.lfzo * p.fnomin;
        for fz in [2000.0, 5400.0, 9000.0] {
            let vx = 16.6;
            let o = mf.evaluate(&MfInput::at(fz, vx, p.nompres), Mode::default());
            let dfz = (fz - f0) / f0;
            let kya = p.pky1 * f0 * (p.pky4 * (fz / (p.pky2 * f0)).atan()).sin() * p.lky;
            let sht = p.qhz1 + p.qhz2 * dfz;
            let bt = (p.qbz1 + p.qbz2 * dfz + p.qbz3 * dfz * dfz) * p.lky / p.lmuy;
            let ct = p.qcz1;
            let dt = (p.qdz1 + p.qdz2 * dfz) * fz * (p.unloaded_radius / f0) * p.ltr;
            let et = ((p.qez1 + p.qez2 * dfz + p.qez3 * dfz * dfz) * (1.0 + p.qez4 * (2.0 / PI) * (bt * ct * sht).atan())).min(1.0);
            let x = bt * sht;
            let trail = dt * (ct * (x - et * (x - x.atan())).atan()).cos() * (vx / (vx + EPS)) * p.lfzo;
            assert!((o.kya / kya - 1.0).abs() < 1e-12, "Fz {fz}: Kya {} vs {kya}", o.kya);
            assert!((o.trail / trail - 1.0).abs() < 1e-12, "Fz {fz}: trail {} vs {trail}", o.trail);
        }
    }

    #[test]
    fn the_contact_is_where_the_crown_ellipses_normal_is_the_camber() {
        // An elliptic crown, MC_CONTOUR_A = 1.2, B = 0.6 of a 0.2 m width:
        // semi-axes a = 0.12 m (lateral), b = 0.06 m (radial), centre at
        // R0 - b. The contact (y, r) returned at camber gamma lies on that
        // ellipse, (y/a)^2 + ((r - R0 + b)/b)^2 = 1, on its outer half, where
        // its normal (y/a^2, (r - R0 + b)/b^2) is at gamma from the wheel's
        // radial direction; at gamma = 0 it is the top, (0, R0). 1e-12.
        let mut mf = tire();
        mf.params_mut().mc_contour_a = 1.2;
        mf.params_mut().mc_contour_b = 0.6;
        let (r0, a, b) = (0.3, 0.12, 0.06);
        assert_eq!(mf.contour(0.0), (0.0, r0));
        for g in [0.3f64, -0.6, 1.0] {
            let (y, r) = mf.contour(g);
            let z = r - (r0 - b);
            assert!(((y / a).powi(2) + (z / b).powi(2) - 1.0).abs() < 1e-12, "gamma {g}: ({y}, {r}) off the ellipse");
            let (ny, nz) = (y / (a * a), z / (b * b));
            assert!(z > 0.0 && (ny * g.cos() - nz * g.sin()).abs() < 1e-12 * ny.hypot(nz), "gamma {g}: normal ({ny}, {nz})");
        }
    }

    #[test]
    fn on_a_round_crown_the_loaded_radius_is_that_of_the_torus() {
        // A circular crown of radius w/2 = 0.1 m (MC_CONTOUR_A = B = 1): at
        // camber gamma the wheel centre stands (R0 - 0.1) cos(gamma) + 0.1
        // above the contact point instead of R0, so the loaded radius is the
        // flat tire's (MC_CONTOUR_A = 0) less 0.3 - (0.2 cos(gamma) + 0.1); the
        // contact sits 0.1 sin(gamma) off the wheel plane.
        let flat = tire();
        let mut round = tire();
        round.params_mut().mc_contour_a = 1.0;
        round.params_mut().mc_contour_b = 1.0;
        let mode = Mode { limits: false, alpha_star: false };
        for g in [0.2f64, 0.5, -0.7] {
            let u = MfInput { gamma: g, ..MfInput::at(3000.0, 20.0, 2.2e5) };
            let (of, or) = (flat.evaluate(&u, mode), round.evaluate(&u, mode));
            let drop = 0.3 - (0.2 * g.cos() + 0.1);
            assert!((of.rl - or.rl - drop).abs() < 1e-12, "gamma {g}: {} vs {}", of.rl - or.rl, drop);
            assert!((or.contact_y - 0.1 * g.sin()).abs() < 1e-12);
            assert_eq!(of.contact_y, 0.0);
        }
    }

    #[test]
    fn at_standstill_without_limits_alpha_star_and_the_residual_torque_are_zero() {
        // At Vx = 0 the book's alpha* = tan(alpha) sgn(Vx) (4.E3) and Dr of
        // the residual torque (4.E78, a factor sgn(Vx)) are 0, sign(0) = 0 as
        // MATLAB's in MFeval. Without the limit checks (whose low-speed
        // reductions zero the slips there anyway) the MF 6.1 sample at alpha
        // 0.1 gives Mzr = 0 and the forces it gives at alpha 0 (exact).
        let mf = mfeval_tire("61");
        let mode = Mode { limits: false, alpha_star: true };
        let u = MfInput { kappa: 0.05, alpha: 0.1, gamma: 0.03, ..MfInput::at(4000.0, 0.0, 2.6e5) };
        let (o, o0) = (mf.evaluate(&u, mode), mf.evaluate(&MfInput { alpha: 0.0, ..u }, mode));
        assert_eq!(o.mzr, 0.0);
        assert_eq!((o.fx, o.fy, o.mz), (o0.fx, o0.fy, o0.mz));
        assert!(o.fx != 0.0 && o.fy != 0.0 && o.fy.is_finite());
    }

    #[test]
    fn at_zero_trail_and_residual_slip_angles_the_equivalent_slips_are_zero_whatever_kappa() {
        // alpha_t,eq = atan(sqrt(tan^2(alpha_t) + (Kxk/Kya')^2 kappa^2)) sgn(alpha_t)
        // (4.E77 as A55 of the MF 6.1 manual, MFeval), and alpha_r,eq the same
        // with alpha_r (A54): 0 where alpha_t or alpha_r is 0, whatever kappa.
        // The MF 6.1 sample with the shifts of both zero at zero slip angle
        // and camber (QHZ1-4 for SHt; PHY1, PHY2, PVY1, PVY2 for SHf = SHy +
        // SVy/Kya', 4.E38) has both 0 at alpha = 0, gamma = 0; there the
        // cosine Magic Formula of the trail and cos(atan(Br alpha_r,eq)) of
        // Mzr are 1: t = Dt cos(alpha') LFZO and Mzr = Dr, by hand from the
        // file (4.E42 at gamma 0, 4.E47 with sgn(Vx) cos(alpha*) = 1; cos(alpha')
        // = Vx / (Vc + eps), 4.E6a), at kappa 0, 0.05, -0.1, two loads and
        // pressures, with and without alpha*; round-off, 1e-12.
        let mut mf = mfeval_tire("61");
        {
            let p = mf.params_mut();
            (p.qhz1, p.qhz2, p.qhz3, p.qhz4) = (0.0, 0.0, 0.0, 0.0);
            (p.phy1, p.phy2, p.pvy1, p.pvy2) = (0.0, 0.0, 0.0, 0.0);
        }
        let p = mf.params().clone();
        let (r0, f0, vx) = (p.unloaded_radius, p.fnomin * p.lfzo, 20.0);
        for mode in [Mode { limits: true, alpha_star: false }, Mode::default()] {
            for (fz, pressure) in [(4000.0, 2.6e5), (7000.0, 2.2e5)] {
                let (dfz, dpi) = ((fz - f0) / f0, (pressure - p.nompres) / p.nompres);
                let dt = (p.qdz1 + p.qdz2 * dfz) * (1.0 - p.ppz1 * dpi) * fz * (r0 / f0) * p.ltr;
                let trail = dt * (vx / (vx + 1e-6)) * p.lfzo;
                let dr = fz * r0 * (p.qdz6 + p.qdz7 * dfz) * p.lres * p.lmuy;
                for kappa in [0.0, 0.05, -0.1] {
                    let o = mf.evaluate(&MfInput { kappa, ..MfInput::at(fz, vx, pressure) }, mode);
                    assert!((o.trail - trail).abs() <= 1e-12 * trail.abs(), "Fz {fz} kappa {kappa}: t {} vs {trail}", o.trail);
                    assert!((o.mzr - dr).abs() <= 1e-12 * dr.abs(), "Fz {fz} kappa {kappa}: Mzr {} vs {dr}", o.mzr);
                }
            }
        }
    }

    #[test]
    fn above_the_bottoming_load_the_contact_patch_is_that_of_the_bottoming_load() {
        // a = R0 (Q_RA2 q + Q_RA1 sqrt(q)), b = WIDTH (Q_RB2 q + Q_RB1 q^(1/3)),
        // q = Fz / (Cz R0), Cz = VERTICAL_STIFFNESS (1 + PFZ1 dpi) (docs/physics.md,
        // MF 6.1 manual), with Fz limited at bottoming: the load
        // (R0 - RIM_RADIUS - BOTTOM_OFFST) Cz at which the deflection reaches
        // the rim less the offset (47 kN for the MF 6.1 sample at 3e5 Pa,
        // above MFeval's largest load, 2 FZMAX = 36 kN). By hand at half and
        // just below that load and at 1.5 and 3 times it; round-off, 1e-12.
        let mf = mfeval_tire("61");
        let p = mf.params().clone();
        let (r0, pressure) = (p.unloaded_radius, 3e5);
        let cz = p.vertical_stiffness * (1.0 + p.pfz1 * (pressure - p.nompres) / p.nompres);
        let bottoming = (r0 - p.rim_radius - p.bottom_offst) * cz;
        assert!(bottoming > 2.0 * p.fzmax);
        let patch = |fz: f64| {
            let q = fz / (cz * r0);
            (r0 * (p.q_ra2 * q + p.q_ra1 * q.sqrt()), p.width * (p.q_rb2 * q + p.q_rb1 * q.cbrt()))
        };
        for (share, limited) in [(0.5, false), (0.999, false), (1.5, true), (3.0, true)] {
            let fz = share * bottoming;
            let o = mf.evaluate(&MfInput { kappa: 0.05, alpha: 0.05, ..MfInput::at(fz, 20.0, pressure) }, Mode::default());
            let (a, b) = patch(if limited { bottoming } else { fz });
            assert!((o.a - a).abs() <= 1e-12 * a && (o.b - b).abs() <= 1e-12 * b, "Fz {fz}: a {} vs {a}, b {} vs {b}", o.a, o.b);
        }
    }

    #[test]
    fn without_q_fz2_the_mf61_deflection_is_the_load_over_the_stiffness() {
        // MF 6.1's load law (docs/physics.md, as MFeval has it):
        // Fz = (1 + Q_V2 (R0 / V0) |omega| - (Q_FCX Fx / FNOMIN)^2 - (Q_FCY Fy / FNOMIN)^2)
        // (1 + PFZ1 dpi) (Q_FZ1 rho / R0 + Q_FZ2 (rho / R0)^2) FNOMIN, with
        // Q_FZ1 = sqrt((Cz R0 / FNOMIN)^2 - 4 Q_FZ2). Both samples have Q_FZ2
        // 20.8 (the quadratic's root); with Q_FZ2 = 0 the law is linear,
        // Q_FZ1 = Cz R0 / FNOMIN, and rho = Fz / (Cz ext): by hand from the
        // file and the point's Fx, Fy and omega (checked against MFeval
        // elsewhere), Rl = R_omega - rho and Cz = Fz / rho, round-off (1e-12).
        let mut p = MfParams::from_json(include_str!("../../../../tests/data/mfeval/MagicFormula61_Parameters.json")).unwrap();
        p.q_fz2 = 0.0;
        let mf = MagicFormula::new(p.clone()).unwrap();
        let r0 = p.unloaded_radius;
        for (fz, kappa, alpha, gamma, vx, pressure) in [
            (1500.0, 0.0, 0.0, 0.0, 10.0, 2.6e5),
            (6752.0, 0.08, -0.1, 0.05, 30.0, 2.2e5),
            (12000.0, -0.1, 0.2, -0.03, 20.0, 3.5e5),
        ] {
            for alpha_star in [false, true] {
                let u = MfInput { fz, kappa, alpha, gamma, vx, pressure, omega: None };
                let o = mf.evaluate(&u, Mode { limits: true, alpha_star });
                let dpi = (pressure - p.nompres) / p.nompres;
                let ext = (1.0 + p.q_v2 * (r0 / p.longvl) * o.omega.abs()
                    - (p.q_fcx * o.fx / p.fnomin).powi(2)
                    - (p.q_fcy * o.fy / p.fnomin).powi(2))
                    * (1.0 + p.pfz1 * dpi);
                let rho = fz / (p.vertical_stiffness * ext);
                let rl = r0 * (p.q_re0 + p.q_v1 * (o.omega * r0 / p.longvl).powi(2)) - rho;
                assert!((o.rho - rho).abs() <= 1e-12 * rho, "Fz {fz}: rho {} vs {rho}", o.rho);
                assert!((o.rl - rl).abs() <= 1e-12 * rl, "Fz {fz}: Rl {} vs {rl}", o.rl);
                assert!((o.cz - fz / rho).abs() <= 1e-12 * fz / rho, "Fz {fz}: Cz {} vs {}", o.cz, fz / rho);
            }
        }
    }

    #[test]
    fn the_mf62_loaded_radius_solves_its_load_law_where_the_law_is_concave() {
        // MF 6.2's Rl is the root of its load law Fz(Rl) = Fz, solved to 1e-9
        // FNOMIN (docs/physics.md). At zero camber the law is (Besselink,
        // Schmeitz and Pacejka 2010, as MFeval has it) Fz = (1 + Q_V2 (R0 / V0)
        // |omega| - (Q_FCX Fx / FNOMIN)^2 - ((rho / R0)^Q_FCY2 Q_FCY Fy / FNOMIN)^2)
        // (1 + PFZ1 dpi) (Q_FZ1 rho / R0 + Q_FZ2 (rho / R0)^2) FNOMIN, rho =
        // R_omega - Rl, Q_FZ1 = sqrt((Cz R0 / FNOMIN)^2 - 4 Q_FZ2). The sample's
        // Q_FZ2 (20.8) makes Fz(Rl) convex, and then the false position always
        // lands on the unloaded side of the root (Fz(x1) < Fz); with Q_FZ2 = -20
        // it is concave (the load still rising with rho up to the bracket's end
        // at half the radius) and it lands on the loaded side, so the end at
        // R_omega is the one the Illinois step must relieve. By hand
        // from the file and the point's Fx, Fy, omega: |Fz(Rl) - Fz| within
        // 1e-9 FNOMIN (and 1e-12 Fz of round-off), from 5 N to 1.5 FNOMIN.
        for q_fz2 in [20.7558, -20.0] {
            let mut p = MfParams::from_json(include_str!("../../../../tests/data/mfeval/MagicFormula62_Parameters.json")).unwrap();
            p.q_fz2 = q_fz2;
            let mf = MagicFormula::new(p.clone()).unwrap();
            let (r0, f0) = (p.unloaded_radius, p.fnomin);
            let q_fz1 = ((p.vertical_stiffness * r0 / f0).powi(2) - 4.0 * q_fz2).sqrt();
            for fz in [5.0, 50.0, 500.0, 3000.0, 6752.0, 10000.0] {
                for (kappa, alpha, vx, pressure) in [(0.0, 0.0, 10.0, 2.6e5), (0.05, -0.08, 25.0, 2.2e5)] {
                    let u = MfInput { fz, kappa, alpha, gamma: 0.0, vx, pressure, omega: None };
                    let o = mf.evaluate(&u, Mode { limits: true, alpha_star: false });
                    let r_omega = r0 * (p.q_re0 + p.q_v1 * (o.omega * r0 / p.longvl).powi(2));
                    let rho = r_omega - o.rl;
                    let dpi = (pressure - p.nompres) / p.nompres;
                    let law = (1.0 + p.q_v2 * (r0 / p.longvl) * o.omega.abs()
                        - (p.q_fcx * o.fx / f0).powi(2)
                        - ((rho / r0).powf(p.q_fcy2) * p.q_fcy * o.fy / f0).powi(2))
                        * (1.0 + p.pfz1 * dpi)
                        * (q_fz1 * rho / r0 + q_fz2 * (rho / r0).powi(2))
                        * f0;
                    let e = (law - fz).abs();
                    assert!(e <= 1e-9 * f0 + 1e-12 * fz, "Q_FZ2 {q_fz2}, Fz {fz}, Vx {vx}: Fz(Rl) {law}, off by {e:.2e} N");
                }
            }
        }
    }

    #[test]
    fn the_mf62_loaded_radius_is_the_root_of_a_nearly_quadratic_load_law() {
        // Without the load's Fx, Fy and speed terms (Q_FCX = Q_FCY = Q_V2 = 0),
        // at NOMPRES and zero camber, MF 6.2's load law is Fz = (Q_FZ1 u +
        // Q_FZ2 u^2) FNOMIN with u = (R_omega - Rl) / R0, whose root is u =
        // 2 (Fz / FNOMIN) / (Q_FZ1 + sqrt(Q_FZ1^2 + 4 Q_FZ2 Fz / FNOMIN)).
        // Q_FZ2 = 84.5, just under (Cz R0 / FNOMIN)^2 / 4 = 84.56 of the
        // sample, leaves Q_FZ1 = 0.49: the law is nearly a parabola, so
        // strongly convex that the plain false position (the end at half the
        // radius never moved, its value never halved) creeps to the root by a
        // few parts in a thousand a step and is still 1e-6 m or more short of
        // it after the solve's 200 steps at loads of a few newtons; Illinois'
        // halving meets it in about a dozen. The solve stops at |Fz(Rl) - Fz|
        // <= 1e-9 FNOMIN, so Rl is within 1e-9 FNOMIN / (dFz/drho) of the root
        // (dFz/drho = (Q_FZ1 + 2 Q_FZ2 u) FNOMIN / R0), 1 to 50 N and 0.5 to
        // 1.5 FNOMIN; R_omega = R0 (Q_RE0 + Q_V1 (omega R0 / V0)^2).
        let mut p = MfParams::from_json(include_str!("../../../../tests/data/mfeval/MagicFormula62_Parameters.json")).unwrap();
        p.q_fz2 = 84.5;
        p.q_fcx = 0.0;
        p.q_fcy = 0.0;
        p.q_v2 = 0.0;
        let mf = MagicFormula::new(p.clone()).unwrap();
        let (r0, f0) = (p.unloaded_radius, p.fnomin);
        let q_fz1 = ((p.vertical_stiffness * r0 / f0).powi(2) - 4.0 * p.q_fz2).sqrt();
        assert!((q_fz1 - 0.486).abs() < 1e-3, "Q_FZ1 {q_fz1}");
        for fz in [1.0, 5.0, 20.0, 50.0, 3376.0, 6752.0, 10128.0] {
            for (kappa, alpha, vx) in [(0.0, 0.0, 10.0), (0.05, -0.08, 25.0)] {
                let u = MfInput { fz, kappa, alpha, gamma: 0.0, vx, pressure: p.nompres, omega: None };
                let o = mf.evaluate(&u, Mode { limits: true, alpha_star: false });
                let r_omega = r0 * (p.q_re0 + p.q_v1 * (o.omega * r0 / p.longvl).powi(2));
                let q = 2.0 * (fz / f0) / (q_fz1 + (q_fz1 * q_fz1 + 4.0 * p.q_fz2 * fz / f0).sqrt());
                let rl = r_omega - q * r0;
                let tol = 1e-9 * f0 / ((q_fz1 + 2.0 * p.q_fz2 * q) * f0 / r0) + 1e-15 * r0;
                let e = (o.rl - rl).abs();
                assert!(e <= tol, "Fz {fz}, Vx {vx}: Rl {} vs {rl}, off by {e:.2e} m (tolerance {tol:.2e})", o.rl);
            }
        }
    }

    #[test]
    fn relaxation_starts_in_the_steady_state_of_its_first_input() {
        // The lag starts where the wheel is (kappa'(0) = kappa(0), alpha'(0) =
        // alpha(0), a steady-state start): the first step returns its input's
        // slips whatever it travels, and the next lags from them by
        // exp(-s / sigma) (s = |Vx| dt = 0.1 m, sigma_x 0.2, sigma_y 0.5 m).
        let mut r = Relaxation::default();
        let u0 = MfInput { kappa: 0.08, alpha: -0.06, ..MfInput::at(1500.0, 10.0, 2e5) };
        let first = r.advance(&u0, 0.01, 0.2, 0.5);
        assert_eq!((first.kappa, first.alpha), (0.08, -0.06));
        let next = r.advance(&MfInput { kappa: 0.0, alpha: 0.0, ..u0 }, 0.01, 0.2, 0.5);
        assert!((next.kappa - 0.08 * (-0.5f64).exp()).abs() < 1e-12, "{}", next.kappa);
        assert!((next.alpha + 0.06 * (-0.2f64).exp()).abs() < 1e-12, "{}", next.alpha);
    }
}
