//! The wheel around the tread band: two sidewalls (fins from the band's
//! edges to the beads), the bead-rim contacts and the rim, which exchange
//! heat with the outside air and the inner air.
//!
//! Each sidewall is axisymmetric: a strip of `nodes` equal cells along its
//! meridian, conducting along it, convecting on its outer face to the
//! outside air and on its inner face to the inner air (each through half the
//! wall's thickness), its perimeter changing linearly from the band's edge to
//! the bead. The last cell touches the rim through the bead seat. The rim is
//! one lumped node (its Biot number is small: aluminium at these
//! coefficients). The sidewalls, rim and inner air are solved together by
//! backward Euler each step; the band's edge cells feed the first sidewall
//! cell through face fluxes of the step's start (explicit, like the band's
//! lateral conduction, and stable below the limit `ThermalModel::new` checks).

use std::f64::consts::PI;

use schemars::JsonSchema;
use serde::Deserialize;

use super::config::{non_negative, positive, InsideConvection};
use super::convection::rotating_disc_h;
use super::material::{Enthalpy, Material};
use super::radiation::OutsideExchange;
use crate::ConfigError;

/// One sidewall (both are the same).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sidewall {
    /// Meridian length from the band's edge to the bead, m.
    pub length: f64,
    pub thickness: f64,
    pub nodes: usize,
    pub material: Material,
    /// Radius of the band's edge (the shoulder) and of the bead, m.
    pub edge_radius: f64,
    pub bead_radius: f64,
}

/// Convection from the rim to the outside air.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum RimConvection {
    /// Constant h, W/(m^2 K).
    Constant { h: f64 },
    /// A disc of the rim's radius rotating at the wheel's spin, blended with
    /// natural convection; `scale` multiplies the Nusselt number.
    RotatingDisc { scale: f64 },
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Rim {
    pub mass: f64,
    /// J/(kg K).
    pub specific_heat: f64,
    /// Radius of the rotating disc of the outside correlation, m.
    pub radius: f64,
    /// Surface the outside air wets (barrel, spokes, flanges), m^2.
    pub outside_area: f64,
    /// The rim well, facing the inner air, m^2.
    pub cavity_area: f64,
    pub outside_convection: RimConvection,
    /// The rim well to the inner air: h = h0 + h1 |v|^exponent.
    pub cavity_convection: InsideConvection,
    /// Contact conductance of each bead on its seat, W/(m^2 K), and the
    /// seat's width, m.
    pub bead_contact_conductance: f64,
    pub bead_seat_width: f64,
    /// Share of the braking power (the brake torque -Fx R0 times the spin) that heats the rim.
    pub brake_share: f64,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
/// The wheel around the band, for the thermal model (the vehicle's wheel is
/// `vehicle::wheels::WheelConfig`).
pub struct ThermalWheel {
    pub sidewall: Sidewall,
    pub rim: Rim,
}

impl ThermalWheel {
    pub fn validate(&self) -> Result<(), ConfigError> {
        let s = &self.sidewall;
        positive("wheel.sidewall.length", s.length)?;
        positive("wheel.sidewall.thickness", s.thickness)?;
        if !(1..=200).contains(&s.nodes) {
            return Err(ConfigError::new("wheel.sidewall.nodes", "1 to 200 nodes"));
        }
        s.material.validate("wheel.sidewall.material")?;
        positive("wheel.sidewall.edge_radius", s.edge_radius)?;
        positive("wheel.sidewall.bead_radius", s.bead_radius)?;
        let r = &self.rim;
        positive("wheel.rim.mass", r.mass)?;
        positive("wheel.rim.specific_heat", r.specific_heat)?;
        positive("wheel.rim.radius", r.radius)?;
        non_negative("wheel.rim.outside_area", r.outside_area)?;
        non_negative("wheel.rim.cavity_area", r.cavity_area)?;
        match r.outside_convection {
            RimConvection::Constant { h } => non_negative("wheel.rim.outside_convection.h", h)?,
            RimConvection::RotatingDisc { scale } => non_negative("wheel.rim.outside_convection.scale", scale)?,
        }
        let c = &r.cavity_convection;
        non_negative("wheel.rim.cavity_convection.h0", c.h0)?;
        non_negative("wheel.rim.cavity_convection.h1", c.h1)?;
        non_negative("wheel.rim.cavity_convection.exponent", c.exponent)?;
        non_negative("wheel.rim.bead_contact_conductance", r.bead_contact_conductance)?;
        non_negative("wheel.rim.bead_seat_width", r.bead_seat_width)?;
        if !(0.0..=1.0).contains(&r.brake_share) {
            return Err(ConfigError::new("wheel.rim.brake_share", "must be within 0..1"));
        }
        Ok(())
    }
}

/// What the environment gives the wheel during one step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WheelDrive {
    /// The outside air (around the rim).
    pub t_air: f64,
    /// What the sidewalls' outer faces exchange with: the tread's outside
    /// film off the patch (air or a warmer's blanket, and radiation).
    pub outside: OutsideExchange,
    /// Inner air to the sidewalls' inner faces (the liner's coefficient), W/(m^2 K).
    pub h_inside: f64,
    pub speed: f64,
    pub spin: f64,
    /// Braking power, W: the brake torque times the spin (0 when driving).
    pub braking: f64,
    pub ambient_pressure: f64,
    /// Heat from the band's edges into each sidewall's first cell, W (left, right).
    pub edge_heat: [f64; 2],
    /// The sidewalls' share of the strain energy loss, W (half in each, by cell volume).
    pub sel: f64,
}

/// The heat flows of one wheel step, W, positive into the wheel.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct WheelPower {
    pub sel: f64,
    pub sidewall_convection: f64,
    pub sidewall_radiation: f64,
    pub rim_convection: f64,
    pub brake: f64,
    /// From the inner air into the sidewalls and rim.
    pub inside: f64,
}

/// The inner air's part of the step's linear system, from the band's
/// elimination: `gain * T_air' + sum g (lin - T_air')` is what the liner
/// takes, written as the air row's terms.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AirRow {
    /// Heat capacity over dt, W/K.
    pub capacity: f64,
    pub temperature: f64,
    /// The liner's terms: `num - den T_air'` is the heat it gives the air.
    pub num: f64,
    pub den: f64,
    pub fixed: bool,
}

/// The sidewalls' and rim's state and the work arrays of their solve.
pub(crate) struct Wheel {
    cfg: ThermalWheel,
    material: Enthalpy,
    /// Per sidewall cell: volume, m^3, and the area of each of its two faces,
    /// m^2; the perimeter of each section between cells (n + 1, the first at
    /// the band's edge, the last at the bead), m.
    volume: Vec<f64>,
    face_area: Vec<f64>,
    perimeter: Vec<f64>,
    ds: f64,
    /// Enthalpy and temperature of each cell, left sidewall first (2n).
    h: Vec<f64>,
    temp: Vec<f64>,
    rim_temperature: f64,
    // Work arrays (2n): heat capacity over dt, the face conductances to the
    // outside and inner air, the Thomas factors, and each cell's new
    // temperature as xa + xb T_air' + xc T_rim' (the chain solved for its
    // right-hand side and for unit inner air and rim temperatures).
    cap: Vec<f64>,
    k: Vec<f64>,
    g_out: Vec<f64>,
    g_in: Vec<f64>,
    cp: Vec<f64>,
    xa: Vec<f64>,
    xb: Vec<f64>,
    xc: Vec<f64>,
}

impl Wheel {
    /// A wheel at the temperatures `initial` (`state_len` values, as `state` gives them).
    pub fn new(cfg: ThermalWheel, initial: &[f64]) -> Self {
        let s = &cfg.sidewall;
        let n = s.nodes;
        let ds = s.length / n as f64;
        let perimeter: Vec<f64> = (0..=n)
            .map(|i| 2.0 * PI * (s.edge_radius + (s.bead_radius - s.edge_radius) * i as f64 / n as f64))
            .collect();
        let face_area: Vec<f64> = (0..n).map(|i| 0.5 * (perimeter[i] + perimeter[i + 1]) * ds).collect();
        let volume: Vec<f64> = face_area.iter().map(|a| a * s.thickness).collect();
        let material = Enthalpy::new(&s.material);
        let temp = initial[..2 * n].to_vec();
        let h = temp.iter().map(|t| material.enthalpy(*t)).collect();
        Self {
            material,
            volume,
            face_area,
            perimeter,
            ds,
            h,
            temp,
            rim_temperature: initial[2 * n],
            cap: vec![0.0; 2 * n],
            k: vec![0.0; 2 * n],
            g_out: vec![0.0; 2 * n],
            g_in: vec![0.0; 2 * n],
            cp: vec![0.0; 2 * n],
            xa: vec![0.0; 2 * n],
            xb: vec![0.0; 2 * n],
            xc: vec![0.0; 2 * n],
            cfg,
        }
    }

    /// Values of the wheel's state: the sidewall cells (left, then right,
    /// band's edge first) and the rim.
    pub fn state_len(cfg: &ThermalWheel) -> usize {
        2 * cfg.sidewall.nodes + 1
    }

    pub fn state(&self) -> Vec<f64> {
        let mut s = self.temp.clone();
        s.push(self.rim_temperature);
        s
    }

    pub fn rim_temperature(&self) -> f64 {
        self.rim_temperature
    }

    /// Mean temperature of each sidewall (by volume), left and right, K.
    pub fn sidewall_temperatures(&self) -> [f64; 2] {
        let n = self.cfg.sidewall.nodes;
        let v: f64 = self.volume.iter().sum();
        let mean = |t: &[f64]| t.iter().zip(&self.volume).map(|(t, v)| t * v).sum::<f64>() / v;
        [mean(&self.temp[..n]), mean(&self.temp[n..])]
    }

    /// Heat content, J (sidewalls relative to their material's reference, the rim to 0 K).
    pub fn stored_energy(&self) -> f64 {
        let n = self.cfg.sidewall.nodes;
        let walls: f64 = (0..2 * n).map(|i| self.h[i] * self.volume[i % n]).sum();
        walls + self.cfg.rim.mass * self.cfg.rim.specific_heat * self.rim_temperature
    }

    /// Conductance from a band cell to the first cell of a sidewall,
    /// W/K: the band's half cell (`half_dy` from its edge face of area
    /// `band_face`, 1/k `inv_k`) in series with the sidewall's half cell
    /// (conductivity `k_wall`) through the share `share` of the wall's
    /// cross-section over the arc `arc` of its edge.
    pub fn edge_conductance(&self, k_wall: f64, half_dy: f64, band_face: f64, inv_k: f64, share: f64, arc: f64) -> f64 {
        1.0 / (half_dy * inv_k / band_face + 0.5 * self.ds / (k_wall * self.cfg.sidewall.thickness * share * arc))
    }

    /// The conductivity of each sidewall's first cell at its temperature, W/(m K) (left, right).
    pub fn edge_conductivities(&self) -> [f64; 2] {
        [self.material.conductivity(self.temp[0]), self.material.conductivity(self.temp[self.cfg.sidewall.nodes])]
    }

    /// For the stability limit of the explicit edge fluxes: the wall's
    /// highest k over its half cell, W/(m^2 K) per unit of cross-section, and
    /// the lowest heat capacity of a first cell, J/K.
    pub fn edge_limits(&self) -> (f64, f64) {
        let m = &self.cfg.sidewall.material;
        let k_max = m.conductivity.value.iter().cloned().fold(0.0, f64::max);
        let c_min = m.density * m.specific_heat.value.iter().cloned().fold(f64::INFINITY, f64::min);
        (k_max / (0.5 * self.ds), c_min * self.volume[0])
    }

    /// Temperature of each sidewall's first cell (at the band's edge), left and right, K.
    pub fn edge_temperatures(&self) -> [f64; 2] {
        [self.temp[0], self.temp[self.cfg.sidewall.nodes]]
    }

    /// Circumference of the sidewalls' edge on the band, m.
    pub fn edge_perimeter(&self) -> f64 {
        self.perimeter[0]
    }

    pub fn thickness(&self) -> f64 {
        self.cfg.sidewall.thickness
    }

    /// One backward-Euler step of the sidewalls, the rim and (unless held)
    /// the inner air, whose row `air` carries the band's liner after its
    /// elimination; returns the inner air's new temperature and the wheel's
    /// heat flows.
    pub fn step(&mut self, dt: f64, d: &WheelDrive, air: AirRow) -> (f64, WheelPower) {
        let s = &self.cfg.sidewall;
        let r = &self.cfg.rim;
        let n = s.nodes;
        let half_t = 0.5 * s.thickness;
        // Each face: half the wall's thickness in series with the film.
        let film = |h: f64, k: f64| if h > 0.0 { 1.0 / (1.0 / h + half_t / k) } else { 0.0 };
        // The walls radiate at their own mean temperature's secant.
        let [left, right] = self.sidewall_temperatures();
        let outside = d.outside.at(0.5 * (left + right));
        let t_rim = self.rim_temperature;
        let rim_out = r.outside_area * match r.outside_convection {
            RimConvection::Constant { h } => h,
            RimConvection::RotatingDisc { scale } => scale * rotating_disc_h(d.spin, r.radius, t_rim, d.t_air, d.ambient_pressure),
        };
        let cc = &r.cavity_convection;
        let rim_in = r.cavity_area * (cc.h0 + cc.h1 * d.speed.abs().powf(cc.exponent));
        let seat = 2.0 * PI * s.bead_radius * r.bead_seat_width * r.bead_contact_conductance;
        let brake = r.brake_share * d.braking.max(0.0);
        let sel_per_volume = 0.5 * d.sel / self.volume.iter().sum::<f64>();

        // The rim's and the air's rows, a (T_rim', T_air') system once the chains are eliminated.
        let c_rim = r.mass * r.specific_heat / dt;
        let (mut rim_diag, mut rim_air, mut rim_rhs) = (c_rim + rim_out + rim_in, -rim_in, c_rim * t_rim + rim_out * d.t_air + brake);
        let (mut air_diag, mut air_rim, mut air_rhs) = (air.capacity + air.den + rim_in, -rim_in, air.capacity * air.temperature + air.num);
        // rho c and 1/k of every cell at once (the band's row evaluation).
        self.material.properties_into(&self.temp, &mut self.cap, &mut self.k);
        for c in 0..2 * n {
            let k = 1.0 / self.k[c];
            self.k[c] = k;
            self.cap[c] *= self.volume[c % n] / dt;
            self.g_out[c] = self.face_area[c % n] * film(outside.h(), k);
            self.g_in[c] = self.face_area[c % n] * film(d.h_inside, k);
        }
        for side in 0..2 {
            let o = side * n;
            let temps = &self.temp[o..o + n];
            let k = &self.k[o..o + n];
            // Between cells i-1 and i, each half cell at its own k; the last
            // cell's half cell in series with the seat's contact.
            let g_face = |i: usize| self.perimeter[i] * s.thickness / (0.5 * self.ds / k[i - 1] + 0.5 * self.ds / k[i]);
            let g_bead = if seat > 0.0 { 1.0 / (0.5 * self.ds / (k[n - 1] * s.thickness * self.perimeter[n]) + 1.0 / seat) } else { 0.0 };
            let (mut cp_prev, mut prev) = (0.0, (0.0, 0.0, 0.0));
            for i in 0..n {
                let c = o + i;
                let g_up = if i > 0 { g_face(i) } else { 0.0 };
                let g_dn = if i + 1 < n { g_face(i + 1) } else { 0.0 };
                let to_rim = if i + 1 == n { g_bead } else { 0.0 };
                let rhs = self.cap[c] * temps[i] + self.g_out[c] * outside.sink() + sel_per_volume * self.volume[i]
                    + if i == 0 { d.edge_heat[side] } else { 0.0 };
                let inv = 1.0 / (self.cap[c] + g_up + g_dn + self.g_out[c] + self.g_in[c] + to_rim + g_up * cp_prev);
                self.cp[c] = -g_dn * inv;
                self.xa[c] = (rhs + g_up * prev.0) * inv;
                self.xb[c] = (self.g_in[c] + g_up * prev.1) * inv;
                self.xc[c] = (to_rim + g_up * prev.2) * inv;
                cp_prev = self.cp[c];
                prev = (self.xa[c], self.xb[c], self.xc[c]);
            }
            for c in (o..o + n - 1).rev() {
                self.xa[c] -= self.cp[c] * self.xa[c + 1];
                self.xb[c] -= self.cp[c] * self.xb[c + 1];
                self.xc[c] -= self.cp[c] * self.xc[c + 1];
            }
            // The rim takes g_bead (T_last' - T_rim'), the air gives g_in (T_air' - T_i').
            let last = o + n - 1;
            rim_diag += g_bead * (1.0 - self.xc[last]);
            rim_air -= g_bead * self.xb[last];
            rim_rhs += g_bead * self.xa[last];
            for c in o..o + n {
                air_diag += self.g_in[c] * (1.0 - self.xb[c]);
                air_rim -= self.g_in[c] * self.xc[c];
                air_rhs += self.g_in[c] * self.xa[c];
            }
        }
        let (t_air, t_rim_new) = if air.fixed {
            (air.temperature, (rim_rhs - rim_air * air.temperature) / rim_diag)
        } else {
            let det = rim_diag * air_diag - rim_air * air_rim;
            ((rim_diag * air_rhs - air_rim * rim_rhs) / det, (air_diag * rim_rhs - rim_air * air_rhs) / det)
        };
        let mut power = WheelPower {
            brake,
            sel: d.sel,
            rim_convection: rim_out * (d.t_air - t_rim_new),
            inside: rim_in * (t_air - t_rim_new),
            ..Default::default()
        };
        let (t_sink, mut flow) = (outside.sink(), 0.0);
        for c in 0..2 * n {
            let t_new = self.xa[c] + self.xb[c] * t_air + self.xc[c] * t_rim_new;
            flow += self.g_out[c] * (t_sink - t_new);
            power.inside += self.g_in[c] * (t_air - t_new);
            // The enthalpy takes exactly the solved heat, as in the band.
            self.h[c] += self.cap[c] * dt / self.volume[c % n] * (t_new - self.temp[c]);
        }
        (power.sidewall_convection, power.sidewall_radiation) = outside.split(flow, 2.0 * self.face_area.iter().sum::<f64>());
        self.material.temperatures_into(&self.h, &mut self.temp);
        self.rim_temperature = t_rim_new;
        (t_air, power)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::thermal::material::PropertyTable;

    const T_AIR: f64 = 300.0;

    fn rubber(k: f64) -> Material {
        Material {
            density: 1150.0,
            specific_heat: PropertyTable { temperature: vec![273.0], value: vec![1500.0] },
            conductivity: PropertyTable { temperature: vec![273.0], value: vec![k] },
        }
    }

    /// A straight sidewall (constant perimeter 2 pi 0.25 m) of 60 mm x 4 mm.
    fn wheel(nodes: usize, seat_conductance: f64) -> ThermalWheel {
        ThermalWheel {
            sidewall: Sidewall { length: 0.06, thickness: 0.004, nodes, material: rubber(0.25), edge_radius: 0.25, bead_radius: 0.25 },
            rim: Rim {
                mass: 4.0, specific_heat: 900.0, radius: 0.22, outside_area: 0.25, cavity_area: 0.0,
                outside_convection: RimConvection::Constant { h: 50.0 },
                cavity_convection: InsideConvection { h0: 0.0, h1: 0.0, exponent: 0.0 },
                bead_contact_conductance: seat_conductance, bead_seat_width: 0.02, brake_share: 0.5,
            },
        }
    }

    fn drive(edge_heat: f64) -> WheelDrive {
        WheelDrive {
            t_air: T_AIR, outside: OutsideExchange { convective: 60.0, t_convective: T_AIR, ..Default::default() }, h_inside: 25.0, speed: 0.0, spin: 0.0, braking: 0.0,
            ambient_pressure: 101_325.0, edge_heat: [edge_heat, 0.5 * edge_heat], sel: 0.0,
        }
    }

    fn held_air() -> AirRow {
        AirRow { capacity: 0.0, temperature: T_AIR, num: 0.0, den: 0.0, fixed: true }
    }

    /// The largest difference of the first wall's n cell centres, on a wall
    /// of length l, from the exact temperature `exact(s)`, K.
    fn centre_error(w: &Wheel, n: usize, l: f64, exact: impl Fn(f64) -> f64) -> f64 {
        let ds = l / n as f64;
        (0..n).map(|i| (w.temp[i] - exact((i as f64 + 0.5) * ds)).abs()).fold(0.0, f64::max)
    }

    /// The observed order between successive halvings of the cells (printed),
    /// each within 1.9 to 2.1.
    fn assert_second_order(label: &str, errors: &[f64], rise: f64) {
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            println!("{label}: error {:.3e} -> {:.3e} K of a {rise:.2} K rise, order {order:.3}", pair[0], pair[1]);
            assert!((1.9..2.1).contains(&order), "order {order}");
        }
    }

    /// The steady sidewall is a fin (Incropera, section 3.6: constant
    /// cross-section, heat Q0 given at its base) convecting on both faces to
    /// air at T_inf through its half thickness, h' = 1/(1/h + t/(2k)), so
    /// m^2 = (h'_out + h'_in) / (k t), and touching at its tip a rim held at
    /// T_inf (a huge outside h) through the seat's conductance G_c:
    /// theta(x) = A cosh(m x) + B sinh(m x) with -k t P theta'(0) = Q0 and
    /// -k t P theta'(L) = G_c theta(L). One step of dt = 1e12 s is the
    /// steady state (the capacities drop out). The cell-centred field
    /// converges to it at second order (observed 1.96, 1.99, 2.00 from 24 to
    /// 192 cells); 24 cells (2.5 mm, the shipped count) are 0.29 K off a
    /// 51 K rise at the base (0.6 %).
    #[test]
    fn a_sidewall_is_a_fin() {
        let (q0, h_c) = (20.0, 100.0);
        let exact = |x: f64| {
            let (k, t, p, l) = (0.25, 0.004, 2.0 * PI * 0.25, 0.06);
            let film = |h: f64| 1.0 / (1.0 / h + 0.5 * t / k);
            let m = ((film(60.0) + film(25.0)) / (k * t)).sqrt();
            let g_c = 2.0 * PI * 0.25 * 0.02 * h_c / p; // per unit of perimeter
            // theta'(0) = m B = -q, q = Q0 / (k t P); at L: -k t (A m sinh + B m cosh) = g_c (A cosh + B sinh).
            let q = q0 / (k * t * p);
            let b = -q / m;
            let (ch, sh) = ((m * l).cosh(), (m * l).sinh());
            let a = -b * (k * t * m * ch + g_c * sh) / (k * t * m * sh + g_c * ch);
            a * (m * x).cosh() + b * (m * x).sinh()
        };
        let mut errors = Vec::new();
        for n in [12, 24, 48, 96, 192] {
            let mut cfg = wheel(n, h_c);
            cfg.rim.outside_convection = RimConvection::Constant { h: 1e15 };
            let mut w = Wheel::new(cfg, &vec![T_AIR; 2 * n + 1]);
            let mut d = drive(q0);
            d.edge_heat = [q0, q0];
            w.step(1e12, &d, held_air());
            let err = centre_error(&w, n, 0.06, |x| T_AIR + exact(x));
            assert!((w.temp[n + 3] - w.temp[3]).abs() < 1e-9, "the two walls differ");
            errors.push((n, err));
        }
        let rise = exact(0.0);
        for pair in errors.windows(2) {
            let order = (pair[0].1 / pair[1].1).log2();
            println!("fin: {} -> {} cells, max error {:.3e} -> {:.3e} K, order {order:.3}", pair[0].0, pair[1].0, pair[0].1, pair[1].1);
            // 12 cells (5 mm) do not yet resolve the decay length 1/m = 4 mm.
            if pair[0].0 >= 24 {
                assert!((1.9..2.1).contains(&order), "order {order}");
            }
        }
        let at_24 = errors[1].1;
        assert!(at_24 < 0.01 * rise, "24 cells: {at_24} K of a {rise} K rise");
    }

    /// A tapered wall (perimeter from 2 pi 0.27 m at the band's edge to 2 pi
    /// 0.216 m at the bead) without convection carries all of Q0 from its
    /// base to a rim held at the air's temperature: steady, T(s) - T_rim =
    /// Q0 (1 / G_seat + integral from s to L of ds' / (k t 2 pi r(s'))), r
    /// linear, so the integral is L ln(r(s) / r_b) / (2 pi k t (r_e - r_b)).
    /// The cell centres converge to it at second order (observed printed):
    /// the perimeters of faces, cells and seat are each where they belong.
    #[test]
    fn a_tapered_wall_conducts_as_its_perimeter_narrows() {
        let (q0, h_c, k, t, l, (re, rb)) = (5.0, 100.0, 0.25, 0.004, 0.06, (0.27, 0.216));
        let seat = 2.0 * PI * rb * 0.02 * h_c;
        let exact = |x: f64| {
            let r = re + (rb - re) * x / l;
            q0 * (1.0 / seat + l * (r / rb).ln() / (2.0 * PI * k * t * (re - rb)))
        };
        let mut errors = Vec::new();
        for n in [6, 12, 24, 48] {
            let mut cfg = wheel(n, h_c);
            cfg.sidewall.edge_radius = re;
            cfg.sidewall.bead_radius = rb;
            cfg.rim.outside_convection = RimConvection::Constant { h: 1e15 };
            let mut w = Wheel::new(cfg, &vec![T_AIR; 2 * n + 1]);
            let d = WheelDrive { outside: OutsideExchange { t_convective: T_AIR, ..Default::default() }, h_inside: 0.0, edge_heat: [q0, q0], ..drive(0.0) };
            w.step(1e12, &d, held_air());
            errors.push(centre_error(&w, n, l, |x| T_AIR + exact(x)));
        }
        let rise = exact(0.0);
        assert_second_order("tapered wall", &errors, rise);
        assert!(errors[2] < 1e-3 * rise, "{errors:?}");
    }

    /// The rim alone (no bead contact, no cavity) cools towards the outside
    /// air as a lumped body: T - T_inf = (T0 - T_inf) exp(-h A t / (m c)),
    /// here tau = 4 * 900 / (50 * 0.25) = 288 s. Backward Euler is first
    /// order in dt (observed order printed): 1.6e-3 of the initial difference
    /// at dt = 1 s over one tau. A brake share heats it by exactly that share
    /// of the braking power, and the heat it books is what it stores.
    #[test]
    fn the_rim_cools_as_a_lumped_body() {
        let tau = 4.0 * 900.0 / (50.0 * 0.25);
        let mut errors = Vec::new();
        for dt in [4.0f64, 2.0, 1.0, 0.5] {
            let mut w = Wheel::new(wheel(4, 0.0), &[T_AIR, T_AIR, T_AIR, T_AIR, T_AIR, T_AIR, T_AIR, T_AIR, T_AIR + 50.0]);
            let d = WheelDrive { edge_heat: [0.0; 2], ..drive(0.0) };
            let steps = (tau / dt).round() as usize;
            for _ in 0..steps {
                w.step(dt, &d, held_air());
            }
            let exact = 50.0 * (-(steps as f64) * dt / tau).exp();
            errors.push((dt, (w.rim_temperature() - T_AIR - exact).abs() / 50.0));
        }
        for pair in errors.windows(2) {
            let order = (pair[0].1 / pair[1].1).log2();
            println!("rim: dt {} -> {} s, relative error {:.3e} -> {:.3e}, order {order:.3}", pair[0].0, pair[1].0, pair[0].1, pair[1].1);
            assert!((0.95..1.05).contains(&order), "order {order}");
        }
        assert!(errors[2].1 < 2e-3, "{:?}", errors);
        // Braking: 10 kW at a share of 0.5 for 1 s into a rim at the air's temperature.
        let mut w = Wheel::new(wheel(4, 0.0), &[T_AIR; 9]);
        let e0 = w.stored_energy();
        let d = WheelDrive { braking: 1e4, edge_heat: [0.0; 2], ..drive(0.0) };
        let (_, p) = w.step(1.0, &d, held_air());
        assert_eq!(p.brake, 5e3);
        assert!((w.stored_energy() - e0 - (p.brake + p.rim_convection + p.sidewall_convection + p.inside)).abs() < 1e-9);
        assert!(p.rim_convection < 0.0 && w.rim_temperature() > T_AIR);
    }

    /// The inner air, the rim and both sidewalls in one step: every heat flow
    /// leaves one part and enters another, so the wheel and the air together
    /// store exactly the heat from outside (edges, strain energy loss, brake,
    /// outside air), for a
    /// short and a long step; the air takes from the wheel what the wheel
    /// books as `inside`.
    #[test]
    fn the_wheel_and_the_inner_air_balance() {
        for dt in [0.1, 50.0] {
            let mut cfg = wheel(8, 300.0);
            cfg.rim.cavity_area = 0.15;
            cfg.rim.cavity_convection = InsideConvection { h0: 5.0, h1: 2.0, exponent: 0.8 };
            cfg.rim.outside_convection = RimConvection::RotatingDisc { scale: 1.0 };
            cfg.sidewall.bead_radius = 0.21;
            let mut start = vec![330.0; 17];
            start[16] = 310.0;
            let mut w = Wheel::new(cfg, &start);
            let (c_air, mut t_air) = (25.0, 320.0);
            let d = WheelDrive { speed: 30.0, spin: 100.0, braking: 2e3, sel: 40.0, ..drive(15.0) };
            for _ in 0..20 {
                let e0 = w.stored_energy() + c_air * t_air;
                let (t, p) = w.step(dt, &d, AirRow { capacity: c_air / dt, temperature: t_air, num: 0.0, den: 0.0, fixed: false });
                let air_gain = c_air * (t - t_air);
                assert!((air_gain + p.inside * dt).abs() < 1e-9 * (p.inside * dt).abs().max(1.0), "{air_gain} vs {}", p.inside * dt);
                t_air = t;
                let outside = (d.edge_heat[0] + d.edge_heat[1]) * dt + (p.sel + p.brake + p.rim_convection + p.sidewall_convection) * dt;
                let change = w.stored_energy() + c_air * t_air - e0;
                assert!((change - outside).abs() < 1e-9 * outside.abs().max(1.0), "dt {dt}: {change} vs {outside}");
            }
        }
    }

    /// A wall of the given radii (band's edge, bead) and material, n cells.
    fn tapered(n: usize, (re, rb): (f64, f64), material: Material) -> ThermalWheel {
        let mut cfg = wheel(n, 100.0);
        cfg.sidewall.edge_radius = re;
        cfg.sidewall.bead_radius = rb;
        cfg.sidewall.material = material;
        cfg
    }

    /// Each invalid entry is refused under its own key; the ends of the
    /// ranges (1 and 200 nodes, a brake share of 0 and 1) are accepted.
    #[test]
    fn a_bad_wheel_is_refused_naming_its_key() {
        assert!(wheel(24, 100.0).validate().is_ok());
        type Edit = fn(&mut ThermalWheel);
        let cases: [(&str, Edit); 21] = [
            ("wheel.sidewall.length", |w| w.sidewall.length = 0.0),
            ("wheel.sidewall.thickness", |w| w.sidewall.thickness = -1e-3),
            ("wheel.sidewall.nodes", |w| w.sidewall.nodes = 0),
            ("wheel.sidewall.nodes", |w| w.sidewall.nodes = 201),
            ("wheel.sidewall.material.density", |w| w.sidewall.material.density = -1.0),
            ("wheel.sidewall.edge_radius", |w| w.sidewall.edge_radius = 0.0),
            ("wheel.sidewall.bead_radius", |w| w.sidewall.bead_radius = f64::NAN),
            ("wheel.rim.mass", |w| w.rim.mass = 0.0),
            ("wheel.rim.specific_heat", |w| w.rim.specific_heat = -900.0),
            ("wheel.rim.radius", |w| w.rim.radius = 0.0),
            ("wheel.rim.outside_area", |w| w.rim.outside_area = -0.1),
            ("wheel.rim.cavity_area", |w| w.rim.cavity_area = -0.1),
            ("wheel.rim.outside_convection.h", |w| w.rim.outside_convection = RimConvection::Constant { h: -1.0 }),
            ("wheel.rim.outside_convection.scale", |w| w.rim.outside_convection = RimConvection::RotatingDisc { scale: -1.0 }),
            ("wheel.rim.cavity_convection.h0", |w| w.rim.cavity_convection.h0 = -1.0),
            ("wheel.rim.cavity_convection.h1", |w| w.rim.cavity_convection.h1 = -1.0),
            ("wheel.rim.cavity_convection.exponent", |w| w.rim.cavity_convection.exponent = -1.0),
            ("wheel.rim.bead_contact_conductance", |w| w.rim.bead_contact_conductance = -1.0),
            ("wheel.rim.bead_seat_width", |w| w.rim.bead_seat_width = -1.0),
            ("wheel.rim.brake_share", |w| w.rim.brake_share = -0.1),
            ("wheel.rim.brake_share", |w| w.rim.brake_share = 1.1),
        ];
        for (key, edit) in cases {
            let mut w = wheel(24, 100.0);
            edit(&mut w);
            assert_eq!(w.validate().err().map(|e| e.key), Some(key.to_string()), "{key}");
        }
        let ends: [Edit; 4] = [
            |w| w.sidewall.nodes = 1,
            |w| w.sidewall.nodes = 200,
            |w| w.rim.brake_share = 0.0,
            |w| w.rim.brake_share = 1.0,
        ];
        for edit in ends {
            let mut w = wheel(24, 100.0);
            edit(&mut w);
            assert!(w.validate().is_ok());
        }
    }

    /// What the band reads of the wheel, by hand on a tapered wall (edge
    /// radius 0.27 m, bead 0.216 m, 4 cells of 15 mm, 4 mm thick) whose
    /// conductivity and capacity vary with temperature: each cell is a
    /// frustum strip, face area pi (r_i + r_i+1) ds and volume that times t;
    /// the sidewall temperatures are the volume means, the stored energy the
    /// cells' rho c (T - 273) V (the enthalpy's zero is the capacity table's
    /// first point; c constant here) plus the rim's m c T. Round-off only:
    /// 1e-12 relative.
    #[test]
    fn the_wheel_s_accessors_follow_its_geometry_and_tables() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        let (n, re, rb, t, ds) = (4, 0.27, 0.216, 0.004, 0.015);
        let r = |i: usize| re + (rb - re) * i as f64 / n as f64;
        let volume = |i: usize| PI * (r(i) + r(i + 1)) * ds * t;
        // Linear k from 0.2 at 273 K to 0.3 at 373 K; c constant.
        let mut m = rubber(0.2);
        m.conductivity = PropertyTable { temperature: vec![273.0, 373.0], value: vec![0.2, 0.3] };
        let temps = [323.0, 313.0, 303.0, 298.0, 348.0, 338.0, 328.0, 318.0, 305.0];
        let w = Wheel::new(tapered(n, (re, rb), m.clone()), &temps);
        assert_eq!(Wheel::state_len(&tapered(n, (re, rb), m.clone())), 9);
        assert_eq!(w.state(), temps.to_vec());
        assert_eq!(w.rim_temperature(), 305.0);
        assert_eq!(w.edge_temperatures(), [323.0, 348.0]);
        let [kl, kr] = w.edge_conductivities();
        assert!(close(kl, 0.25) && close(kr, 0.275), "{kl} {kr}");
        assert!(close(w.edge_perimeter(), 2.0 * PI * re));
        assert_eq!(w.thickness(), t);
        let v: f64 = (0..n).map(volume).sum();
        let mean = |o: usize| (0..n).map(|i| temps[o + i] * volume(i)).sum::<f64>() / v;
        let [left, right] = w.sidewall_temperatures();
        assert!(close(left, mean(0)) && close(right, mean(n)), "{left} {right}");
        let walls: f64 = (0..2 * n).map(|c| 1150.0 * 1500.0 * (temps[c] - 273.0) * volume(c % n)).sum();
        assert!(close(w.stored_energy(), walls + 4.0 * 900.0 * 305.0), "{}", w.stored_energy());
        // The band's half cell (half_dy / (k_band band_face)) in series with
        // the wall's half cell (ds/2 / (k_wall t share arc)).
        let (k_wall, half_dy, band_face, k_band, share, arc) = (0.25, 0.01, 2e-5, 0.3, 0.25, 0.1);
        let by_hand = 1.0 / (half_dy / (k_band * band_face) + 0.5 * ds / (k_wall * t * share * arc));
        let g = w.edge_conductance(k_wall, half_dy, band_face, 1.0 / k_band, share, arc);
        assert!(close(g, by_hand), "{g} vs {by_hand}");
        // The stability limit's inputs: the table's highest k over the half
        // cell, and the table's lowest rho c times the first cell's volume.
        m.conductivity = PropertyTable { temperature: vec![273.0, 323.0, 373.0], value: vec![0.2, 0.35, 0.3] };
        m.specific_heat = PropertyTable { temperature: vec![273.0, 323.0, 373.0], value: vec![1500.0, 1300.0, 1400.0] };
        let (k_half, c_first) = Wheel::new(tapered(n, (re, rb), m), &temps).edge_limits();
        assert!(close(k_half, 0.35 / (0.5 * ds)) && close(c_first, 1150.0 * 1300.0 * volume(0)), "{k_half} {c_first}");
    }

    /// Walls radiate with the secant coefficient at their mean temperature:
    /// for tapered walls (frustums from r 0.27 m at the band's edge to
    /// 0.216 m at the bead, off their seats) held at one temperature Tw (a
    /// step of 1 ns, k so high that the half thickness adds nothing: 2e-12
    /// m^2 K/W against the film's 1.4e-2), the radiative flow is the
    /// Stefan-Boltzmann flux eps sigma (Tr^4 - Tw^4) over both walls' outer
    /// faces, 2 pi (r_e + r_b) L, the convective h_c (Tc - Tw) over the same
    /// area, with the sinks apart (Tc 300 K, Tr 280 K), and the inner faces
    /// take h_in (T_in - Tw) from the inner air held at 320 K over as much.
    /// With the walls at 350 and 330 K, the secant is taken at 340 K for
    /// both. The walls move by 5e-10 K in the step: 1e-8 relative.
    #[test]
    fn sidewalls_radiate_at_their_mean_temperature() {
        let (eps, h_c, tc, tr, h_in, t_in) = (0.9, 60.0, 300.0, 280.0, 25.0, 320.0);
        let mut cfg = tapered(6, (0.27, 0.216), rubber(1e9));
        cfg.rim.bead_contact_conductance = 0.0;
        let area = 2.0 * PI * (0.27 + 0.216) * 0.06;
        let d = WheelDrive {
            outside: OutsideExchange { convective: h_c, t_convective: tc, radiative: 1.0, t_radiant: tr, emissivity: eps },
            h_inside: h_in, edge_heat: [0.0; 2], ..drive(0.0)
        };
        let air = AirRow { temperature: t_in, ..held_air() };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-8 * b.abs();
        let mut w = Wheel::new(cfg.clone(), &[350.0; 13]);
        let (_, p) = w.step(1e-9, &d, air);
        let radiated = eps * crate::thermal::radiation::STEFAN_BOLTZMANN * (tr.powi(4) - 350f64.powi(4)) * area;
        assert!(close(p.sidewall_radiation, radiated), "{} vs {radiated}", p.sidewall_radiation);
        assert!(close(p.sidewall_convection, h_c * (tc - 350.0) * area), "{}", p.sidewall_convection);
        assert!(close(p.inside, h_in * (t_in - 350.0) * area), "{}", p.inside);
        let mut start = [350.0; 13];
        start[6..12].fill(330.0);
        let mut w = Wheel::new(cfg, &start);
        let (_, p) = w.step(1e-9, &d, air);
        let h_r = eps * crate::thermal::radiation::STEFAN_BOLTZMANN * (340f64.powi(2) + tr * tr) * (340.0 + tr);
        let radiated = h_r * 0.5 * area * ((tr - 350.0) + (tr - 330.0));
        assert!(close(p.sidewall_radiation, radiated), "{} vs {radiated}", p.sidewall_radiation);
        assert!(close(p.sidewall_convection, h_c * 0.5 * area * ((tc - 350.0) + (tc - 330.0))), "{}", p.sidewall_convection);
        assert!(close(p.inside, h_in * 0.5 * area * ((t_in - 350.0) + (t_in - 330.0))), "{}", p.inside);
    }

    /// A straight wall whose conductivity rises with temperature (k = 0.2 +
    /// 0.002 (T - 273 K), 0.26 to 0.38 W/(m K) here) carries Q0 = 2 W from
    /// its base to a rim held at the air's temperature, without convection.
    /// Steady, Kirchhoff's transform U(T) = integral of k dT is linear
    /// along the wall: U(T(x)) = U(T_L) + Q0 (L - x) / (t P), with T_L =
    /// T_rim + Q0 / G_seat at the bead; U is quadratic in T, so T(x) is a
    /// root by hand. Each step takes k at the field of its start, so steps
    /// of 1e12 s are a fixed-point iteration on the steady state (60 of
    /// them, converged to round-off, 1e-9 K). The faces join two half cells, each at
    /// its own k: the cell centres converge at second order (observed
    /// printed); a face taking one cell's k for both halves errs by O(ds)
    /// per face, first order.
    #[test]
    fn a_wall_whose_conductivity_rises_with_temperature_conducts_as_kirchhoff_says() {
        let (q0, h_c, t, l, p) = (2.0, 100.0, 0.004, 0.06, 2.0 * PI * 0.25);
        let seat = 2.0 * PI * 0.25 * 0.02 * h_c;
        let u = |temp: f64| 0.2 * (temp - 273.0) + 0.001 * (temp - 273.0).powi(2);
        let t_l = T_AIR + q0 / seat;
        let exact = |x: f64| {
            let target = u(t_l) + q0 * (l - x) / (t * p);
            273.0 + (-0.2 + (0.04 + 0.004 * target).sqrt()) / 0.002
        };
        let mut errors = Vec::new();
        for n in [12, 24, 48, 96] {
            let mut cfg = wheel(n, h_c);
            cfg.sidewall.material.conductivity = PropertyTable { temperature: vec![273.0, 473.0], value: vec![0.2, 0.6] };
            cfg.rim.outside_convection = RimConvection::Constant { h: 1e15 };
            let mut w = Wheel::new(cfg, &vec![T_AIR; 2 * n + 1]);
            let d = WheelDrive { outside: OutsideExchange { t_convective: T_AIR, ..Default::default() }, h_inside: 0.0, edge_heat: [q0, q0], ..drive(0.0) };
            let mut before = w.state();
            for _ in 0..60 {
                before = w.state();
                w.step(1e12, &d, held_air());
            }
            let change = (0..n).map(|i| (w.temp[i] - before[i]).abs()).fold(0.0, f64::max);
            assert!(change < 1e-9, "not converged: {change}");
            errors.push(centre_error(&w, n, l, &exact));
        }
        let rise = exact(0.0) - T_AIR;
        assert_second_order("k(T) wall", &errors, rise);
        assert!(errors[1] < 1e-3 * rise, "{errors:?}");
    }

    /// A tapered wall of one temperature, off its seat, between the outside
    /// air (h_o 60 W/(m^2 K) at 300 K) and the inner air (h_i 25 at 320 K):
    /// every cell has face area over volume 1/t, so the wall stays uniform
    /// (no conduction along it) and cools as a slab of its thickness, one
    /// backward-Euler step T' = (C T + h'_o T_o + h'_i T_i) / (C + h'_o +
    /// h'_i) per unit of face, C = rho c t / dt, each film through half the
    /// wall, h' = 1 / (1/h + t/(2k)). Three steps of 20 s; round-off, 1e-9 K.
    #[test]
    fn a_uniform_wall_cools_as_a_slab_of_its_thickness() {
        let (t, k, dt, t_in) = (0.004, 0.25, 20.0, 320.0);
        let mut cfg = tapered(8, (0.27, 0.216), rubber(k));
        cfg.rim.bead_contact_conductance = 0.0;
        let d = WheelDrive { edge_heat: [0.0; 2], ..drive(0.0) };
        let film = |h: f64| 1.0 / (1.0 / h + 0.5 * t / k);
        let c = 1150.0 * 1500.0 * t / dt;
        let mut w = Wheel::new(cfg, &[350.0; 17]);
        let mut by_hand = 350.0;
        for _ in 0..3 {
            w.step(dt, &d, AirRow { temperature: t_in, ..held_air() });
            by_hand = (c * by_hand + film(60.0) * T_AIR + film(25.0) * t_in) / (c + film(60.0) + film(25.0));
            assert!(w.state()[..16].iter().all(|x| (x - by_hand).abs() < 1e-9), "{:?} vs {by_hand}", w.state());
        }
    }

    /// The rim off its beads (no seat contact) is one lumped node between
    /// the outside air (a rotating disc, Nusselt scaled by 1.3), the inner
    /// air through the well (h0 + h1 |v|^n, driven backwards) and the brake;
    /// the walls do not see the inner air (h_inside 0). One backward-Euler
    /// step: with the inner air held at 320 K, (C + Go + Gi) T' = C T + Go
    /// Tout + Gi Tin + brake, C = m c / dt, Go and Gi at the step's start;
    /// with the inner air modelled (its row's capacity, and the liner's
    /// num - den T_air'), each of the two bodies' balances holds. Round-off:
    /// 1e-12.
    #[test]
    fn the_rim_exchanges_with_both_airs_and_the_brake() {
        let mut cfg = wheel(4, 0.0);
        cfg.rim.cavity_area = 0.15;
        cfg.rim.cavity_convection = InsideConvection { h0: 5.0, h1: 2.0, exponent: 0.8 };
        cfg.rim.outside_convection = RimConvection::RotatingDisc { scale: 1.3 };
        let d = WheelDrive { speed: -30.0, spin: 100.0, braking: 2e3, h_inside: 0.0, edge_heat: [0.0; 2], ..drive(0.0) };
        let (dt, t0, t_in) = (2.0, 350.0, 320.0);
        let mut start = [T_AIR; 9];
        start[8] = t0;
        let g_o = 0.25 * 1.3 * rotating_disc_h(100.0, 0.22, t0, T_AIR, 101_325.0);
        let g_i = 0.15 * (5.0 + 2.0 * 30f64.powf(0.8));
        let c = 4.0 * 900.0 / dt;
        let mut w = Wheel::new(cfg.clone(), &start);
        let (t_air, p) = w.step(dt, &d, AirRow { temperature: t_in, ..held_air() });
        let t1 = (c * t0 + g_o * T_AIR + g_i * t_in + 1e3) / (c + g_o + g_i);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert_eq!(t_air, t_in);
        assert!(close(w.rim_temperature(), t1), "{} vs {t1}", w.rim_temperature());
        assert!(close(p.rim_convection, g_o * (T_AIR - t1)) && close(p.inside, g_i * (t_in - t1)), "{p:?}");
        assert_eq!(p.brake, 1e3);
        let mut w = Wheel::new(cfg, &start);
        let air = AirRow { capacity: 25.0 / dt, temperature: t_in, num: 40.0, den: 0.5, fixed: false };
        let (ta, p) = w.step(dt, &d, air);
        let tr = w.rim_temperature();
        let rim = c * (tr - t0) - (g_o * (T_AIR - tr) + g_i * (ta - tr) + 1e3);
        let inner = air.capacity * (ta - t_in) - (air.num - air.den * ta + g_i * (tr - ta));
        assert!(rim.abs() < 1e-12 * c * t0 && inner.abs() < 1e-12 * air.capacity * t_in, "{rim} {inner}");
        assert!(close(p.inside, g_i * (ta - tr)), "{p:?}");
        assert!(ta > t_in, "the warmer rim warms the inner air: {ta}");
    }
}
