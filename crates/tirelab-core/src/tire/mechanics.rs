//! The mechanics of a tire stepped in time (Magic Formula with first-order
//! slip relaxation, or the brush model): substeps, relaxation and the heat
//! they dissipate.

use super::{MechanicsConfig, WheelState};
use crate::mechanics::brush::{BrushInput, BrushModel};
use crate::mechanics::mf::{wheel_spin, MagicFormula, MfInput, MfOutput, MfParams, Mode, Relaxation};
use crate::patch::Patch;
use crate::ConfigError;

named_record! {
    /// What the mechanics give for a step (means over the step), SI.
    pub struct MechanicsOutput {
        fx: "Fx",
        fy: "Fy",
        mz: "Mz",
        mx: "Mx",
        my: "My",
        /// Wheel spin rate used, rad/s.
        omega: "omega",
        /// Effective rolling radius, m (the Magic Formula's; else the unloaded radius).
        re: "Re",
        /// Slips at the contact: the Magic Formula's lagged slips, the brush's wheel slips.
        kappa_contact: "kappa_contact",
        alpha_contact: "alpha_contact",
        /// Sliding power at the road, W: the Magic Formula's forces times the
        /// contact slip speeds (paper eq. 8), the brush's friction loss.
        friction_power: "friction_power",
        /// Power lost in the tread rubber (brush), W.
        hysteresis_power: "hysteresis_power",
        /// Area of the patch that touches the road, m^2: the brush's loaded
        /// bristles (less than the patch on a texture), the patch for the Magic Formula.
        real_contact_area: "real_contact_area",
        /// Share of Fz carried by sliding bristles (brush).
        sliding_share: "sliding_share",
    }
}


const N_MECH: usize = MechanicsOutput::NAMES.len();

/// The step lengths of a component.
#[derive(Debug, Clone, Copy)]
pub struct Rates {
    /// Longest mechanics substep, s.
    pub mechanics_dt: f64,
    /// Longest Magic Formula substep as a share of its relaxation time sigma / |vx|.
    pub relaxation_fraction: f64,
}

impl Default for Rates {
    fn default() -> Self {
        Self { mechanics_dt: 1e-3, relaxation_fraction: 0.5 }
    }
}

impl Rates {
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !(self.mechanics_dt > 0.0 && self.mechanics_dt.is_finite()) {
            return Err(ConfigError::new("coupled.mechanics_dt", "must be finite and positive"));
        }
        if !(self.relaxation_fraction > 0.0 && self.relaxation_fraction.is_finite()) {
            return Err(ConfigError::new("coupled.relaxation_fraction", "must be finite and positive"));
        }
        Ok(())
    }
}

/// What the rest of the tire gives the mechanics for a step.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    /// Grip factor on the friction coefficients.
    pub grip: f64,
    /// Inflation gauge pressure, Pa: the tire's (the inner air's when
    /// coupled), for the Magic Formula alone the caller's.
    pub p_gauge: f64,
    /// The contact patch (None in the air, or not known: the Magic Formula alone).
    pub patch: Option<Patch>,
    /// Rolling radius when no Magic Formula gives one, m.
    pub radius: f64,
    /// The wheel's spin about the road normal, rad/s, when a vehicle model
    /// knows it (camber spin and yaw rate); None: the camber spin `omega
    /// sin(gamma)` alone.
    pub normal_spin: Option<f64>,
}

enum Model {
    Mf {
        mf: Box<MagicFormula>,
        mode: Mode,
        relax: Option<Relaxation>,
        sigma: (f64, f64),
        /// LMUX, LMUY of the file (the grip factor multiplies them).
        lmu: (f64, f64),
        last: MfOutput,
        /// The contact slips (kappa', alpha') of the last substep.
        contact: (f64, f64),
    },
    Brush {
        brush: Box<BrushModel>,
        /// The tire's Magic Formula, for the slip and camber stiffnesses the
        /// brush matches and for the effective rolling radius.
        stiffness: Option<Box<MagicFormula>>,
    },
}

/// The power the Magic Formula's forces dissipate in the patch, W: the
/// work the wheel loses to them, `-(Fx Vsx + Fy Vsy + Mz omega sin(gamma))`
/// with the slip velocities of the contact, `Vsx = -kappa' |vx|`, `Vsy =
/// tan(alpha') |vx|` (the patch slides at the relaxed slips; the carcass
/// stores the difference), and the spin of a cambered wheel about the road
/// normal (`omega sin(gamma)` from the camber, plus the yaw rate when the
/// vehicle gives it: the turn slip, against which the aligning moment
/// works), never negative. The source's eq. 8 (`|Fx kappa' vx| + |Fy
/// tan(alpha') vx|`) is this without camber, where each force opposes its
/// slip; with camber the camber thrust is not dissipative and the aligning
/// moment is (docs/physics.md, section 11).
fn sliding_power(o: &MfOutput, kappa: f64, alpha: f64, v: f64, normal_spin: f64) -> f64 {
    (o.fx * kappa * v - o.fy * alpha.tan() * v - o.mz * normal_spin).max(0.0)
}

/// The Magic Formula's input at the wheel state `w` and gauge pressure
/// `p_gauge`: the wheel's slips, and its spin from its own slip (not a lagged
/// contact slip).
fn mf_input(mf: &MagicFormula, mode: Mode, w: &WheelState, p_gauge: f64) -> MfInput {
    let omega = mf.spin(w.fz, w.vx, w.slip_ratio, p_gauge, mode).1;
    MfInput { fz: w.fz, kappa: w.slip_ratio, alpha: w.slip_angle, gamma: w.camber, vx: w.vx, pressure: p_gauge, omega: Some(omega) }
}

/// The mechanics of a tire stepped in time: substeps, slip relaxation and
/// the heat they dissipate. The one stepping code of the core.
pub struct Mechanics {
    model: Model,
    rates: Rates,
}

impl Mechanics {
    pub fn new(cfg: MechanicsConfig, rates: Rates) -> Result<Self, ConfigError> {
        rates.validate()?;
        let model = match cfg {
            MechanicsConfig::Mf { params, limits, alpha_star, transient } => {
                return Self::magic_formula(*params, Mode { limits, alpha_star }, transient, rates);
            }
            MechanicsConfig::Brush { params, magic_formula } => Model::Brush {
                brush: Box::new(BrushModel::new(params)?),
                stiffness: magic_formula.map(|p| MagicFormula::new(*p).map(Box::new)).transpose()?,
            },
        };
        Ok(Self { model, rates })
    }

    /// The Magic Formula alone, with first-order relaxation when `transient`.
    pub fn magic_formula(params: MfParams, mode: Mode, transient: bool, rates: Rates) -> Result<Self, ConfigError> {
        rates.validate()?;
        let lmu = (params.lmux, params.lmuy);
        let mf = Box::new(MagicFormula::new(params)?);
        let relax = transient.then(Relaxation::default);
        Ok(Self { model: Model::Mf { mf, mode, relax, sigma: (0.0, 0.0), lmu, last: MfOutput::default(), contact: (0.0, 0.0) }, rates })
    }

    pub fn rates(&self) -> Rates {
        self.rates
    }

    /// The tire's Magic Formula: the model itself, or the brush's stiffness
    /// reference (None for a brush without one).
    pub fn mf(&self) -> Option<&MagicFormula> {
        match &self.model {
            Model::Mf { mf, .. } => Some(mf),
            Model::Brush { stiffness, .. } => stiffness.as_deref(),
        }
    }

    /// The Magic Formula's full output at the last substep (None for the brush).
    pub fn last_mf(&self) -> Option<&MfOutput> {
        match &self.model {
            Model::Mf { last, .. } => Some(last),
            Model::Brush { .. } => None,
        }
    }

    /// The Magic Formula's contact slips (kappa', alpha') at the last
    /// substep (the wheel's in steady state); None for the brush, whose
    /// bristles carry the slip history instead.
    pub fn contact_slips(&self) -> Option<(f64, f64)> {
        match &self.model {
            Model::Mf { contact, .. } => Some(*contact),
            Model::Brush { .. } => None,
        }
    }

    /// The Magic Formula's output at the wheel state `w` with the contact
    /// slips `contact_slips` (kappa', alpha') in place of the wheel's, as a
    /// substep evaluates it (its input, `grip` on the file's LMUX and LMUY,
    /// gauge pressure `p_gauge`) but advancing nothing: the relaxed tire at a
    /// given slip state, for a linearization. None for the brush.
    pub fn mf_at_contact_slips(&self, w: &WheelState, contact_slips: (f64, f64), grip: f64, p_gauge: f64) -> Option<MfOutput> {
        let Model::Mf { mf, mode, lmu, .. } = &self.model else {
            return None;
        };
        let mut mf = MagicFormula::clone(mf);
        let p = mf.params_mut();
        p.lmux = lmu.0 * grip;
        p.lmuy = lmu.1 * grip;
        let input = MfInput { kappa: contact_slips.0, alpha: contact_slips.1, ..mf_input(&mf, *mode, w, p_gauge) };
        Some(mf.evaluate(&input, *mode))
    }

    /// Longest substep at this wheel state.
    fn max_substep(&self, w: &WheelState) -> f64 {
        let mut h = self.rates.mechanics_dt;
        if let Model::Mf { relax: Some(_), sigma, .. } = &self.model {
            let s = match (sigma.0 > 0.0, sigma.1 > 0.0) {
                (true, true) => sigma.0.min(sigma.1),
                (true, false) => sigma.0,
                (false, true) => sigma.1,
                (false, false) => f64::INFINITY,
            };
            if w.vx != 0.0 {
                h = h.min(self.rates.relaxation_fraction * s / w.vx.abs());
            }
        }
        h
    }

    /// Advances `dt` at the held wheel state and contact, in equal substeps
    /// of at most `max_substep`; the means over `dt`.
    pub fn advance(&mut self, w: &WheelState, c: &Contact, dt: f64) -> MechanicsOutput {
        let n = ((dt / self.max_substep(w) - 1e-9).ceil() as usize).max(1);
        let h = dt / n as f64;
        if n == 1 {
            return self.substep(w, c, h);
        }
        let mut acc = [0.0; N_MECH];
        for _ in 0..n {
            let o = self.substep(w, c, h).as_array();
            acc.iter_mut().zip(o).for_each(|(s, v)| *s += v);
        }
        MechanicsOutput::from_array(acc.map(|v| v / n as f64))
    }

    fn substep(&mut self, w: &WheelState, c: &Contact, h: f64) -> MechanicsOutput {
        let patch_area = c.patch.map_or(0.0, |p| p.area);
        match &mut self.model {
            Model::Mf { mf, mode, relax, sigma, lmu, last, contact } => {
                {
                    let p = mf.params_mut();
                    p.lmux = lmu.0 * c.grip;
                    p.lmuy = lmu.1 * c.grip;
                }
                let input = mf_input(mf, *mode, w, c.p_gauge);
                let input = match relax {
                    Some(r) => r.advance(&input, h, sigma.0, sigma.1),
                    None => input,
                };
                let o = mf.evaluate(&input, *mode);
                *sigma = (o.sigma_x, o.sigma_y);
                *last = o;
                *contact = (input.kappa, input.alpha);
                let v = w.vx.abs();
                let normal_spin = c.normal_spin.unwrap_or(o.omega * w.camber.sin());
                let friction_power = sliding_power(&o, input.kappa, input.alpha, v, normal_spin);
                MechanicsOutput {
                    fx: o.fx,
                    fy: o.fy,
                    mz: o.mz,
                    mx: o.mx,
                    my: o.my,
                    omega: o.omega,
                    re: o.re,
                    kappa_contact: input.kappa,
                    alpha_contact: input.alpha,
                    friction_power,
                    hysteresis_power: 0.0,
                    real_contact_area: if o.fz > 0.0 { patch_area } else { 0.0 },
                    sliding_share: 0.0,
                }
            }
            Model::Brush { brush, stiffness } => {
                let (a, b) = c.patch.map_or((0.0, 0.0), |p| (0.5 * p.length, 0.5 * p.width));
                let (re, omega, targets) = match stiffness {
                    Some(mf) => {
                        let mode = Mode::default();
                        let (re, omega) = mf.spin(w.fz, w.vx, w.slip_ratio, c.p_gauge, mode);
                        let at = MfInput { gamma: w.camber, ..MfInput::at(w.fz, w.vx, c.p_gauge) };
                        let (kxk, kya, kyg) = mf.slip_stiffnesses(&at, mode);
                        (re, omega, (kxk, -kya, -kyg))
                    }
                    None => (c.radius, wheel_spin(w.vx, w.slip_ratio, c.radius), (0.0, 0.0, 0.0)),
                };
                let input = BrushInput {
                    fz: w.fz,
                    vx: w.vx,
                    kappa: w.slip_ratio,
                    alpha: w.slip_angle,
                    gamma: w.camber,
                    a,
                    b,
                    radius: re,
                    grip: c.grip,
                    slip_stiffness: targets.0,
                    cornering_stiffness: targets.1,
                    camber_stiffness: targets.2,
                };
                let o = brush.step(&input, h);
                MechanicsOutput {
                    fx: o.fx,
                    fy: o.fy,
                    mz: o.mz,
                    mx: 0.0,
                    my: 0.0,
                    omega,
                    re,
                    kappa_contact: w.slip_ratio,
                    alpha_contact: w.slip_angle,
                    friction_power: o.friction_power,
                    hysteresis_power: o.hysteresis_power,
                    real_contact_area: o.contact_area,
                    sliding_share: o.sliding_share,
                }
            }
        }
    }
}


#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::*;
    use crate::mechanics::brush::BrushParams;

    const P: f64 = 1.9e5;

    fn contact(grip: f64, patch: Option<Patch>) -> Contact {
        Contact { grip, p_gauge: P, patch, radius: 0.3149, normal_spin: None }
    }

    fn transient() -> Mechanics {
        Mechanics::magic_formula(mf_params(), Mode::default(), true, Rates::default()).unwrap()
    }

    fn brush(params: BrushParams, magic_formula: Option<MfParams>) -> Mechanics {
        let cfg = MechanicsConfig::Brush { params, magic_formula: magic_formula.map(Box::new) };
        Mechanics::new(cfg, Rates::default()).unwrap()
    }

    #[test]
    fn rates_must_be_finite_and_positive() {
        assert!(Rates::default().validate().is_ok());
        assert!(Rates { mechanics_dt: 1e-300, relaxation_fraction: 1e-300 }.validate().is_ok());
        for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = Rates { mechanics_dt: bad, ..Default::default() }.validate().unwrap_err();
            assert_eq!(e.key, "coupled.mechanics_dt", "{bad}");
            let e = Rates { relaxation_fraction: bad, ..Default::default() }.validate().unwrap_err();
            assert_eq!(e.key, "coupled.relaxation_fraction", "{bad}");
            assert!(Mechanics::magic_formula(mf_params(), Mode::default(), true, Rates { mechanics_dt: bad, ..Default::default() }).is_err());
        }
        let rates = Rates { mechanics_dt: 2.5e-3, relaxation_fraction: 0.3 };
        let m = Mechanics::magic_formula(mf_params(), Mode::default(), false, rates).unwrap();
        assert_eq!((m.rates().mechanics_dt, m.rates().relaxation_fraction), (2.5e-3, 0.3));
        let m = Mechanics::new(mf(true), rates).unwrap();
        assert_eq!((m.rates().mechanics_dt, m.rates().relaxation_fraction), (2.5e-3, 0.3));
    }

    /// A slip step on the relaxed Magic Formula: the substeps are the
    /// `ceil(dt / h_max)` equal ones of h_max = min(mechanics_dt, 0.5
    /// min(sigma_x, sigma_y) / |vx|), and the output is the mean of the first
    /// order responses kappa' = kappa (1 - exp(-s / sigma_x)) (alpha' with
    /// sigma_y) at their ends. At 1100 N sigma_x is the shorter, at 3000 N
    /// sigma_y; at 5 m/s and in 1 ms steps mechanics_dt binds (exactly 1 and
    /// 3 substeps despite round-off in dt / mechanics_dt).
    #[test]
    fn substeps_are_as_many_as_the_relaxation_and_mechanics_dt_ask() {
        for (fz, vx, dt, shorter_x) in [(1100.0, 100.0, 0.02, Some(true)), (3000.0, 150.0, 0.02, Some(false)), (1100.0, 5.0, 1e-3, None), (1100.0, 5.0, 3e-3, None), (1100.0, 5.0, 0.02, None)] {
            let mut m = transient();
            let c = contact(1.0, None);
            m.advance(&wheel(fz, vx, 0.0, 0.0, 0.0), &c, 1e-3);
            let (sx, sy) = m.last_mf().map(|o| (o.sigma_x, o.sigma_y)).unwrap();
            if let Some(x) = shorter_x {
                assert_eq!(sx < sy, x, "Fz {fz}: {sx} {sy}");
            }
            let h_max = (0.5 * sx.min(sy) / vx).min(1e-3);
            assert_eq!(h_max == 1e-3, shorter_x.is_none());
            let n = ((dt / h_max - 1e-9).ceil() as usize).max(1);
            let (kappa, alpha) = (0.02, 0.03);
            let o = m.advance(&wheel(fz, vx, kappa, alpha, 0.0), &c, dt);
            let s = |i: usize| vx * dt * (i + 1) as f64 / n as f64;
            let mean = |target: f64, sigma: f64| (0..n).map(|i| target * (1.0 - (-s(i) / sigma).exp())).sum::<f64>() / n as f64;
            let (ek, ea) = (mean(kappa, sx), mean(alpha, sy));
            assert!((o.kappa_contact - ek).abs() < 1e-12 * kappa, "Fz {fz} vx {vx} dt {dt} (n {n}): {} vs {ek}", o.kappa_contact);
            assert!((o.alpha_contact - ea).abs() < 1e-12 * alpha, "Fz {fz} vx {vx} dt {dt} (n {n}): {} vs {ea}", o.alpha_contact);
            // The lagged slips at the end of the last substep.
            let end = (kappa * (1.0 - (-vx * dt / sx).exp()), alpha * (1.0 - (-vx * dt / sy).exp()));
            let slips = m.contact_slips().unwrap();
            assert!((slips.0 - end.0).abs() < 1e-12 * kappa && (slips.1 - end.1).abs() < 1e-12 * alpha, "{slips:?} vs {end:?}");
        }
    }

    /// The sliding power is Fx kappa' |vx| - Fy tan(alpha') |vx| - Mz omega
    /// sin(gamma), the forces times the slip speeds of the contact slips (here
    /// mid-transient, so not the wheel's slips), in one substep; at zero
    /// camber the source's eq. 8, |Fx kappa' vx| + |Fy tan(alpha') vx|.
    #[test]
    fn friction_power_is_the_forces_times_the_contact_slip_speeds() {
        let mut m = transient();
        let c = contact(1.0, None);
        let vx = 25.0;
        m.advance(&wheel(1100.0, vx, 0.0, 0.0, 0.2), &c, 1e-3);
        for _ in 0..3 {
            let o = m.advance(&wheel(1100.0, vx, -0.05, 0.04, 0.2), &c, 1e-3);
            assert!(o.kappa_contact < 0.0 && o.kappa_contact > -0.05 && o.alpha_contact > 0.0 && o.alpha_contact < 0.04);
            let expected = o.fx * o.kappa_contact * vx - o.fy * o.alpha_contact.tan() * vx - o.mz * o.omega * 0.2f64.sin();
            assert!(o.fx.abs() > 10.0 && o.fy.abs() > 10.0 && o.mz.abs() > 0.1);
            assert!((o.friction_power - expected).abs() < 1e-12 * expected, "{} vs {expected}", o.friction_power);
        }
        // Upright, each force opposes its slip: eq. 8.
        let mut m = transient();
        for _ in 0..3 {
            let o = m.advance(&wheel(1100.0, vx, -0.05, 0.04, 0.0), &c, 1e-3);
            let eq8 = (o.fx * o.kappa_contact * vx).abs() + (o.fy * o.alpha_contact.tan() * vx).abs();
            assert!((o.friction_power - eq8).abs() < 1e-12 * eq8, "{} vs {eq8}", o.friction_power);
        }
    }

    /// The grip factor multiplies the file's LMUX and LMUY (not the values
    /// of the previous substep): the same forces as a Magic Formula whose
    /// file has LMUX and LMUY scaled by it.
    #[test]
    fn the_grip_factor_multiplies_lmux_and_lmuy_of_the_file() {
        let mut params = mf_params();
        params.lmux = 1.1;
        params.lmuy = 0.9;
        let mode = Mode::default();
        let mut m = Mechanics::magic_formula(params.clone(), mode, false, Rates::default()).unwrap();
        let w = wheel(1100.0, 20.0, 0.12, 0.15, 0.3);
        for grip in [0.8, 1.25, 0.8] {
            let o = m.advance(&w, &contact(grip, None), 1e-3);
            let mut scaled = params.clone();
            scaled.lmux = 1.1 * grip;
            scaled.lmuy = 0.9 * grip;
            let mf = MagicFormula::new(scaled).unwrap();
            let omega = mf.spin(w.fz, w.vx, w.slip_ratio, P, mode).1;
            let u = MfInput { fz: w.fz, kappa: w.slip_ratio, alpha: w.slip_angle, gamma: w.camber, vx: w.vx, pressure: P, omega: Some(omega) };
            let e = mf.evaluate(&u, mode);
            for (got, want) in [(o.fx, e.fx), (o.fy, e.fy), (o.mz, e.mz)] {
                assert!((got - want).abs() <= 1e-12 * want.abs(), "grip {grip}: {got} vs {want}");
            }
        }
    }

    /// The Magic Formula's real contact area is the patch it is given while
    /// the wheel carries load, zero in the air (whatever patch it is given).
    #[test]
    fn real_contact_area_is_the_patch_under_load_and_zero_in_the_air() {
        let patch = Patch { length: 0.12, width: 0.064, area: 6.1e-3, y_centre: 0.0 };
        for transient_mf in [false, true] {
            let mut m = Mechanics::magic_formula(mf_params(), Mode::default(), transient_mf, Rates::default()).unwrap();
            for (fz, area) in [(1100.0, 6.1e-3), (0.0, 0.0), (-20.0, 0.0), (1.0, 6.1e-3)] {
                let o = m.advance(&wheel(fz, 20.0, 0.02, 0.03, 0.1), &contact(1.0, Some(patch)), 1e-3);
                assert_eq!(o.real_contact_area, area, "Fz {fz}");
                if fz <= 0.0 {
                    assert_eq!((o.fx, o.fy), (0.0, 0.0), "Fz {fz}");
                }
            }
        }
    }

    /// On a smooth road every bristle in the patch carries load: the brush's
    /// contact area is its rectangle 2a x 2b, with a and b the half length and
    /// half width of the patch given (to a bristle spacing, 1 % here).
    #[test]
    fn the_brush_spans_the_patch_it_is_given() {
        for (length, width) in [(0.12, 0.064), (0.09, 0.05)] {
            let patch = Patch { length, width, area: 0.25 * std::f64::consts::PI * length * width, y_centre: 0.0 };
            let mut m = brush(brush_params(2e7, 0.0, 0.0), None);
            // (the patch fills from its leading edge in a passage, 6 ms)
            m.advance(&wheel(1100.0, 20.0, 0.02, 0.01, 0.0), &contact(1.0, Some(patch)), 0.02);
            let o = m.advance(&wheel(1100.0, 20.0, 0.02, 0.01, 0.0), &contact(1.0, Some(patch)), 5e-3);
            assert!((o.real_contact_area / (length * width) - 1.0).abs() < 0.011, "{} vs {}", o.real_contact_area, length * width);
            // No Magic Formula: the unloaded radius turns the slip into the spin.
            assert_eq!(o.re, 0.3149);
            assert!((o.omega - 20.0 * 1.02 / 0.3149).abs() < 1e-12 * o.omega);
        }
    }

    /// The cornering stiffness the brush takes from the Magic Formula is
    /// Kya at the wheel's camber (PKY3: 7.5 % less at 0.3 rad): with a grip
    /// factor of 100 no bristle slides, so the bristles superpose exactly and
    /// Fy(alpha, gamma) - Fy(0, gamma) = Kya(gamma) tan(alpha).
    #[test]
    fn the_brush_takes_the_cornering_stiffness_at_the_camber() {
        let gamma = 0.3;
        let patch = thermal(0.1).patch_at(1100.0, P, gamma).unwrap().unwrap();
        let steady = |alpha: f64| {
            let mut m = brush(brush_params(2e7, 0.0, 0.0), Some(mf_params()));
            let c = contact(100.0, Some(patch));
            m.advance(&wheel(1100.0, 20.0, 0.0, alpha, gamma), &c, 0.02);
            m.advance(&wheel(1100.0, 20.0, 0.0, alpha, gamma), &c, 0.2).fy
        };
        let small = 1e-4;
        let kya_brush = (steady(small) - steady(0.0)) / small.tan();
        let mf = MagicFormula::new(mf_params()).unwrap();
        let at = |g: f64| mf.slip_stiffnesses(&MfInput { gamma: g, ..MfInput::at(1100.0, 20.0, P) }, Mode::default()).1;
        assert!((at(gamma) / at(0.0) - 1.0).abs() > 0.05, "the camber must change Kya for this test to mean anything");
        assert!((kya_brush / at(gamma) - 1.0).abs() < 5e-5, "{kya_brush} vs {}", at(gamma));
    }

    #[test]
    fn only_the_magic_formula_has_an_output_of_its_own() {
        let mut m = brush(brush_params(2e7, 0.0, 0.0), None);
        assert!(m.last_mf().is_none());
        m.advance(&wheel(1100.0, 20.0, 0.02, 0.03, 0.0), &contact(1.0, None), 1e-3);
        assert!(m.last_mf().is_none() && m.contact_slips().is_none());
        let mut m = Mechanics::magic_formula(mf_params(), Mode::default(), false, Rates::default()).unwrap();
        let o = m.advance(&wheel(1100.0, 20.0, 0.02, 0.03, 0.0), &contact(1.0, None), 1e-3);
        let last = m.last_mf().unwrap();
        assert_eq!((last.fx, last.fy, last.re, last.omega), (o.fx, o.fy, o.re, o.omega));
        // Steady state: the contact slips are the wheel's.
        assert_eq!(m.contact_slips(), Some((0.02, 0.03)));
    }
}
