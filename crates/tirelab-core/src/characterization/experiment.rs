//! The laser experiment: a laminate of the tire's layers under the spot,
//! flat (the spot and the heated region, a few mm, are small against the
//! tire's radii), on a 3D finite-volume grid of one quarter of it (the spot
//! is centred: the planes x = 0 and y = 0 are planes of symmetry).
//!
//! - Conduction: rho c dT/dt = div(k grad T), each layer of constant rho c
//!   and conductivity, through the thickness (z) and in the plane (x, y; a
//!   layer with cords conducts differently along them), harmonic-mean face
//!   conductances. x runs along the circumference, y across the tread. The
//!   far edges are adiabatic (the domain is chosen large against the heated
//!   region).
//! - The laser: a flux on the outer face, absorptivity x power, Gaussian
//!   (q = 2 P / (pi w^2) exp(-2 r^2 / w^2), w the 1/e^2 radius) or top-hat
//!   (P / (pi a^2) within r < a), on from `on` to `off`; each surface cell
//!   gets the exact integral of the profile over it.
//! - Both faces: convection h (T - T_amb) and radiation e sigma (T^4 -
//!   T_amb^4), linearised about the step's start (the secant), taken at the
//!   face temperature of the half-cell Robin condition with the laser flux
//!   in it (the flux enters the surface condition, not the cell: second
//!   order in the grid).
//! - Time: Douglas' ADI (the explicit predictor, then one implicit
//!   correction per direction, each a set of tridiagonal solves; Crank-
//!   Nicolson weighting): second order in dt, unconditionally stable. After
//!   each switch of the laser the steps start at dt / 32 and double.
//! - Cameras: the face temperature field at pixel positions (cubic between
//!   cell centres, their mirror images across the symmetry planes among
//!   them), at their frame times.

use schemars::JsonSchema;
use serde::Deserialize;

use crate::thermal::radiation::STEFAN_BOLTZMANN;
use crate::ConfigError;

/// One layer of the laminate, from the tread surface inwards.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExperimentLayer {
    pub name: String,
    /// m
    pub thickness: f64,
    /// Volumetric heat capacity rho c, J/(m^3 K).
    pub heat_capacity: f64,
    /// Through the thickness, W/(m K).
    pub conductivity: f64,
    /// The in-plane conductivities over the through one: across the tread
    /// (y) and along the circumference (x), as the tire's layers give them
    /// (a cord layer conducts along its cords).
    pub conductivity_ratio: [f64; 2],
    /// Cells through the layer.
    pub cells: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LaserProfile {
    Gaussian,
    TopHat,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Laser {
    /// W, emitted.
    pub power: f64,
    /// Share of it the tread absorbs.
    pub absorptivity: f64,
    /// m: the 1/e^2 radius (Gaussian) or the radius (top-hat).
    pub radius: f64,
    pub profile: LaserProfile,
    /// s
    pub on: f64,
    pub off: f64,
}

/// What a face exchanges with its surroundings.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FaceExchange {
    /// W/(m^2 K)
    pub convection: f64,
    pub emissivity: f64,
    /// K
    pub ambient: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Face {
    Outer,
    Inner,
}

/// A pixel's position on its face, from the spot's centre, m.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Pixel {
    pub x: f64,
    pub y: f64,
}

/// A thermal camera: the face it sees, its pixels and its frame rate.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub face: Face,
    pub pixels: Vec<Pixel>,
    /// The frame times, s, increasing, within the run.
    pub times: Vec<f64>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExperimentConfig {
    pub layers: Vec<ExperimentLayer>,
    /// The in-plane cells' edges along each of x and y, m, from the spot's
    /// centre (0) to half the sample's side (the domain is the quarter
    /// 0..half width squared).
    pub in_plane_edges: Vec<f64>,
    pub laser: Laser,
    pub outer: FaceExchange,
    pub inner: FaceExchange,
    /// K
    pub initial_temperature: f64,
    /// s
    pub dt: f64,
    /// s
    pub duration: f64,
    pub cameras: Vec<Camera>,
}



fn positive(key: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(key, &format!("{v}: must be a positive number")))
    }
}

impl ExperimentConfig {
    /// Half the sample's side, m.
    pub fn half_width(&self) -> f64 {
        *self.in_plane_edges.last().unwrap_or(&0.0)
    }

    pub fn from_json(text: &str) -> Result<Self, ConfigError> {
        crate::contract::from_json("experiment", text)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        if self.layers.is_empty() {
            return Err(ConfigError::new("layers", "at least one layer"));
        }
        for (i, l) in self.layers.iter().enumerate() {
            let key = |k: &str| format!("layers.{i}.{k}");
            positive(&key("thickness"), l.thickness)?;
            positive(&key("heat_capacity"), l.heat_capacity)?;
            positive(&key("conductivity"), l.conductivity)?;
            positive(&key("conductivity_ratio.0"), l.conductivity_ratio[0])?;
            positive(&key("conductivity_ratio.1"), l.conductivity_ratio[1])?;
            if l.cells == 0 || l.cells > 200 {
                return Err(ConfigError::new(&key("cells"), "1 to 200"));
            }
        }
        let e = &self.in_plane_edges;
        if e.len() < 3 || e.len() > 401 {
            return Err(ConfigError::new("in_plane_edges", &format!("{} edges: 2 to 400 cells", e.len().saturating_sub(1))));
        }
        if e[0] != 0.0 || e.windows(2).any(|w| !(w[1] > w[0]) || !w[1].is_finite()) {
            return Err(ConfigError::new("in_plane_edges", "must start at 0 and increase"));
        }
        let half_width = self.half_width();
        let l = &self.laser;
        positive("laser.power", l.power)?;
        positive("laser.radius", l.radius)?;
        if !(l.absorptivity > 0.0 && l.absorptivity <= 1.0) {
            return Err(ConfigError::new("laser.absorptivity", &format!("{}: in (0, 1]", l.absorptivity)));
        }
        if l.radius >= half_width {
            return Err(ConfigError::new("laser.radius", &format!(
                "{} m: the spot is larger than the sample's half width {} m", l.radius, half_width)));
        }
        if !(l.on >= 0.0 && l.off > l.on && l.off.is_finite()) {
            return Err(ConfigError::new("laser.off", &format!("on {} s, off {} s: 0 <= on < off", l.on, l.off)));
        }
        for (face, f) in [("outer", &self.outer), ("inner", &self.inner)] {
            if !(f.convection >= 0.0 && f.convection.is_finite()) {
                return Err(ConfigError::new(&format!("{face}.convection"), "must be 0 or more"));
            }
            if !(0.0..=1.0).contains(&f.emissivity) {
                return Err(ConfigError::new(&format!("{face}.emissivity"), "0 to 1"));
            }
            positive(&format!("{face}.ambient"), f.ambient)?;
        }
        positive("initial_temperature", self.initial_temperature)?;
        positive("dt", self.dt)?;
        positive("duration", self.duration)?;
        if self.duration / self.dt > 1e7 {
            return Err(ConfigError::new("dt", "more than 1e7 steps"));
        }
        for (i, c) in self.cameras.iter().enumerate() {
            if let Some(w) = c.times.windows(2).position(|w| !(w[1] > w[0])) {
                return Err(ConfigError::new(&format!("cameras.{i}.times"), &format!(
                    "frame {} at {} s does not follow {} s: times must increase", w + 1, c.times[w + 1], c.times[w])));
            }
            if let Some(t) = c.times.iter().find(|t| !(**t >= 0.0 && **t <= self.duration)) {
                return Err(ConfigError::new(&format!("cameras.{i}.times"), &format!(
                    "{t} s is outside the run (0 to {} s)", self.duration)));
            }
            if let Some(p) = c.pixels.iter().find(|p| !(p.x.abs() <= half_width && p.y.abs() <= half_width)) {
                return Err(ConfigError::new(&format!("cameras.{i}.pixels"), &format!(
                    "({}, {}) m is off the sample (half width {} m)", p.x, p.y, half_width)));
            }
        }
        Ok(())
    }
}

/// The laser's power (W, absorbed) into [x0, x1] x [y0, y1] of the quarter plane.
fn laser_power(l: &Laser, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let p = l.power * l.absorptivity;
    match l.profile {
        LaserProfile::Gaussian => {
            let s = std::f64::consts::SQRT_2 / l.radius;
            let e = |a: f64, b: f64| libm::erf(s * b) - libm::erf(s * a);
            0.25 * p * e(x0, x1) * e(y0, y1)
        }
        LaserProfile::TopHat => p / (std::f64::consts::PI * l.radius * l.radius) * disc_area(l.radius, x0, x1, y0, y1),
    }
}

/// Area of [x0, x1] x [y0, y1] (x0, y0 >= 0) within the disc of radius a at the origin.
fn disc_area(a: f64, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    // integral over x of clamp(sqrt(a^2 - x^2), y0, y1) - y0, in pieces where
    // the clamp is y1, sqrt or y0 (the antiderivative of sqrt(a^2 - x^2) is exact)
    let f = |x: f64| {
        let x = x.clamp(-a, a);
        0.5 * (x * (a * a - x * x).max(0.0).sqrt() + a * a * (x / a).asin())
    };
    let cross = |y: f64| if y >= a { 0.0 } else { (a * a - y * y).sqrt() };
    let (c1, c0) = (cross(y1), cross(y0)); // sqrt(a^2 - x^2) = y1 at c1, = y0 at c0 (c1 <= c0)
    let (x1, a0) = (x1.min(a), x0);
    if a0 >= x1 {
        return 0.0;
    }
    let mut area = 0.0;
    let full_end = c1.clamp(a0, x1); // up to here the chord height passes y1
    area += (full_end - a0) * (y1 - y0);
    let curve_end = c0.clamp(full_end, x1);
    area += f(curve_end) - f(full_end) - y0 * (curve_end - full_end);
    area.max(0.0)
}

/// The first step after a switch of the laser, as a share of dt; each step
/// then is at most the time since the switch plus this (doubling).
const RAMP_FIRST: f64 = 1.0 / 32.0;

/// The experiment's grid, its coefficients and state.
///
/// Every coefficient is per unit heat capacity (1/s): with the grid the same
/// along x and y and each layer uniform, the in-plane ones depend only on
/// the layer and the cell's position along its line, and the through ones
/// only on the layer; so the x and y lines share one factorization per
/// layer, computed once per step size.
pub struct LaserExperiment {
    cfg: ExperimentConfig,
    /// Cell edges: x and y (the same), z from the tread surface (0) down.
    xe: Vec<f64>,
    ze: Vec<f64>,
    nx: usize,
    nz: usize,
    /// Per z cell: heat capacity rho c, through and in-plane conductivity.
    cap: Vec<f64>,
    kz: Vec<f64>,
    /// Per surface cell (x, y): the absorbed laser flux, W/m^2, its average over the cell.
    flux: Vec<f64>,
    /// In-plane conductance to the next and previous cell over the cell's
    /// capacity, along x and along y, at (k nx + i); 0 at the line's ends.
    next: [Vec<f64>; 2],
    prev: [Vec<f64>; 2],
    /// Through conductance to the cell below (`down`) and above (`up`)
    /// over the capacity, per layer cell k; 0 at the faces.
    down: Vec<f64>,
    up: Vec<f64>,
    t: Vec<f64>,
    time: f64,
    work: Work,
}

/// What a step works in, allocated once.
#[derive(Default)]
struct Work {
    /// Face exchange per capacity (1/s) and source per capacity (K/s), per (x, y).
    b_out: Vec<f64>,
    b_in: Vec<f64>,
    s_out: Vec<f64>,
    s_in: Vec<f64>,
    /// A_d u per direction, K/s.
    lx: Vec<f64>,
    ly: Vec<f64>,
    lz: Vec<f64>,
    v: Vec<f64>,
    /// The z lines' modified upper diagonal (their ends differ per line).
    zc: Vec<f64>,
    /// The in-plane lines' factorization (x, then y), per (k nx + i), for step `factored`.
    factored: f64,
    lo: [Vec<f64>; 2],
    inv: [Vec<f64>; 2],
    cp: [Vec<f64>; 2],
}

impl LaserExperiment {
    pub fn new(cfg: ExperimentConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let xe = cfg.in_plane_edges.clone();
        let nx = xe.len() - 1;
        let (mut ze, mut cap, mut kz, mut kxy) = (vec![0.0], vec![], vec![], vec![]);
        for l in &cfg.layers {
            for _ in 0..l.cells {
                ze.push(ze.last().unwrap() + l.thickness / l.cells as f64);
                cap.push(l.heat_capacity);
                kz.push(l.conductivity);
                // x along the circumference, y across the tread
                kxy.push([l.conductivity * l.conductivity_ratio[1], l.conductivity * l.conductivity_ratio[0]]);
            }
        }
        let nz = cap.len();
        let width = |i: usize| xe[i + 1] - xe[i];
        let depth = |k: usize| ze[k + 1] - ze[k];
        let mut flux = vec![0.0; nx * nx];
        for j in 0..nx {
            for i in 0..nx {
                flux[j * nx + i] = laser_power(&cfg.laser, xe[i], xe[i + 1], xe[j], xe[j + 1]) / (width(i) * width(j));
            }
        }
        // in-plane: k A / d over cap V = k / (cap w_i d) (half cells in series, one conductivity)
        let mut next = [vec![0.0; nz * nx], vec![0.0; nz * nx]];
        let mut prev = next.clone();
        for a in 0..2 {
            for k in 0..nz {
                for i in 0..nx - 1 {
                    let d = 0.5 * (width(i) + width(i + 1));
                    next[a][k * nx + i] = kxy[k][a] / (cap[k] * width(i) * d);
                    prev[a][k * nx + i + 1] = kxy[k][a] / (cap[k] * width(i + 1) * d);
                }
            }
        }
        // through: A / R over cap A dz, R the two half cells' resistances in series
        let (mut down, mut up) = (vec![0.0; nz], vec![0.0; nz]);
        for k in 0..nz - 1 {
            let r = 0.5 * depth(k) / kz[k] + 0.5 * depth(k + 1) / kz[k + 1];
            down[k] = 1.0 / (r * cap[k] * depth(k));
            up[k + 1] = 1.0 / (r * cap[k + 1] * depth(k + 1));
        }
        let (n, s) = (nx * nx * nz, nx * nx);
        let work = Work {
            b_out: vec![0.0; s], b_in: vec![0.0; s], s_out: vec![0.0; s], s_in: vec![0.0; s],
            lx: vec![0.0; n], ly: vec![0.0; n], lz: vec![0.0; n], v: vec![0.0; n], zc: vec![0.0; n],
            factored: f64::NAN, lo: next.clone(), inv: next.clone(), cp: next.clone(),
        };
        let t = vec![cfg.initial_temperature; n];
        Ok(Self { cfg, xe, ze, nx, nz, cap, kz, flux, next, prev, down, up, t, time: 0.0, work })
    }

    #[cfg(test)]
    fn idx(&self, i: usize, j: usize, k: usize) -> usize {
        (k * self.nx + j) * self.nx + i
    }

    /// The laser's absorbed power over the quarter, W (a quarter of the whole).
    pub fn quarter_power(&self) -> f64 {
        let w = |i: usize| self.xe[i + 1] - self.xe[i];
        (0..self.nx * self.nx).map(|s| self.flux[s] * w(s % self.nx) * w(s / self.nx)).sum()
    }

    /// The laser's on-share of [t0, t1].
    fn on_share(&self, t0: f64, t1: f64) -> f64 {
        let (on, off) = (self.cfg.laser.on, self.cfg.laser.off);
        ((t1.min(off) - t0.max(on)).max(0.0)) / (t1 - t0)
    }

    /// The Robin conductance per unit area to the ambient: convection and
    /// the secant radiation coefficient at the face temperature `ts`, W/(m^2 K).
    fn exchange(f: &FaceExchange, ts: f64) -> f64 {
        f.convection + f.emissivity * STEFAN_BOLTZMANN * (ts * ts + f.ambient * f.ambient) * (ts + f.ambient)
    }

    /// The face, its exchange and its cell layer.
    fn face(&self, face: Face) -> (&FaceExchange, usize) {
        match face {
            Face::Outer => (&self.cfg.outer, 0),
            Face::Inner => (&self.cfg.inner, self.nz - 1),
        }
    }

    /// The conductance per unit area from the face cell's centre to the face, 2 k / dz.
    fn half_cell(&self, k: usize) -> f64 {
        2.0 * self.kz[k] / (self.ze[k + 1] - self.ze[k])
    }

    /// The face temperature of the half-cell Robin condition at surface cell
    /// s: g (T_s - T_c) balances the exchange H (T_s - T_amb) and, on the
    /// outer face, the laser flux q: T_s = (q + H T_amb + g T_c) / (H + g).
    /// H is taken at the face's own temperature (a few fixed-point passes).
    fn face_temperature(&self, s: usize, face: Face, share: f64) -> (f64, f64) {
        let (f, k) = self.face(face);
        let g = self.half_cell(k);
        let q = if face == Face::Outer { share * self.flux[s] } else { 0.0 };
        let tc = self.t[k * self.nx * self.nx + s];
        let (mut ts, mut h) = (tc, 0.0);
        for _ in 0..3 {
            h = Self::exchange(f, ts);
            ts = (q + h * f.ambient + g * tc) / (h + g);
        }
        (ts, h)
    }

    /// The face temperature field, K, one per (x, y) cell. The laser is as
    /// it was just before `time`: the face temperature is continuous in
    /// time, and at a switch the half cell with the flux it had is the
    /// accurate one (the other would jump by q dz / (2 k)).
    pub fn face_field(&self, face: Face) -> Vec<f64> {
        let share = if self.time > self.cfg.laser.on && self.time <= self.cfg.laser.off { 1.0 } else { 0.0 };
        (0..self.nx * self.nx).map(|s| self.face_temperature(s, face, share).0).collect()
    }

    /// Factors the in-plane lines' tridiagonal (I - th A) for th = dt / 2,
    /// per direction and layer.
    fn factor_in_plane(&mut self, th: f64) {
        let nx = self.nx;
        let w = &mut self.work;
        for a in 0..2 {
            for k in 0..self.nz {
                let row = k * nx..(k + 1) * nx;
                let (r, l) = (&self.next[a][row.clone()], &self.prev[a][row.clone()]);
                let (lo, inv, cp) = (&mut w.lo[a][row.clone()], &mut w.inv[a][row.clone()], &mut w.cp[a][row]);
                for i in 0..nx {
                    lo[i] = -th * l[i];
                    let m = 1.0 + th * (l[i] + r[i]) - if i > 0 { lo[i] * cp[i - 1] } else { 0.0 };
                    inv[i] = 1.0 / m;
                    cp[i] = -th * r[i] * inv[i];
                }
            }
        }
        w.factored = th;
    }

    /// One step of `dt`: Douglas' ADI with Crank-Nicolson weighting. The
    /// predictor v = u + dt (A u + s), then per direction d in turn
    /// (I - dt/2 A_d) w = v - dt/2 A_d u; A = A_x + A_y + A_z, the faces'
    /// exchange in A_z, the ambient and the laser in s.
    pub fn step(&mut self, dt: f64) {
        let (nx, nz) = (self.nx, self.nz);
        let plane = nx * nx;
        let th = 0.5 * dt;
        if self.work.factored != th {
            self.factor_in_plane(th);
        }
        let share = self.on_share(self.time, self.time + dt);
        let mut w = std::mem::take(&mut self.work);
        // the faces: cell centre to ambient through the half cell and the film, per capacity;
        // the share g / (H + g) of the laser flux reaches the cell
        for (face, b, src) in [(Face::Outer, &mut w.b_out, &mut w.s_out), (Face::Inner, &mut w.b_in, &mut w.s_in)] {
            let (f, k) = self.face(face);
            let g = self.half_cell(k);
            let per_cap = 1.0 / (self.cap[k] * (self.ze[k + 1] - self.ze[k]));
            for s in 0..plane {
                let h = self.face_temperature(s, face, share).1;
                let q = if face == Face::Outer { share * self.flux[s] } else { 0.0 };
                b[s] = h * g / (h + g) * per_cap;
                src[s] = (b[s] * f.ambient) + q * g / (h + g) * per_cap;
            }
        }
        let u = &self.t;
        let (lx, ly, lz, v) = (&mut w.lx, &mut w.ly, &mut w.lz, &mut w.v);
        lx.fill(0.0);
        ly.fill(0.0);
        lz.fill(0.0);
        for k in 0..nz {
            let (r, l) = (&self.next[0][k * nx..(k + 1) * nx], &self.prev[0][k * nx..(k + 1) * nx]);
            let (ry, ly_) = (&self.next[1][k * nx..(k + 1) * nx], &self.prev[1][k * nx..(k + 1) * nx]);
            for j in 0..nx {
                let c0 = (k * nx + j) * nx;
                let (row, out) = (&u[c0..c0 + nx], &mut lx[c0..c0 + nx]);
                for i in 0..nx - 1 {
                    let d = row[i + 1] - row[i];
                    out[i] += r[i] * d;
                    out[i + 1] -= l[i + 1] * d;
                }
                if j + 1 < nx {
                    let (a, b) = (&u[c0..c0 + nx], &u[c0 + nx..c0 + 2 * nx]);
                    let (lya, lyb) = ly[c0..c0 + 2 * nx].split_at_mut(nx);
                    let (rj, lj) = (ry[j], ly_[j + 1]);
                    for i in 0..nx {
                        let d = b[i] - a[i];
                        lya[i] += rj * d;
                        lyb[i] -= lj * d;
                    }
                }
            }
            if k + 1 < nz {
                let c0 = k * plane;
                let (a, b) = (&u[c0..c0 + plane], &u[c0 + plane..c0 + 2 * plane]);
                let (lza, lzb) = lz[c0..c0 + 2 * plane].split_at_mut(plane);
                let (dk, uk) = (self.down[k], self.up[k + 1]);
                for s in 0..plane {
                    let d = b[s] - a[s];
                    lza[s] += dk * d;
                    lzb[s] -= uk * d;
                }
            }
        }
        let bottom = (nz - 1) * plane;
        for s in 0..plane {
            lz[s] -= w.b_out[s] * u[s];
            lz[bottom + s] -= w.b_in[s] * u[bottom + s];
        }
        for c in 0..u.len() {
            v[c] = u[c] + dt * (lx[c] + ly[c] + lz[c]);
        }
        for s in 0..plane {
            v[s] += dt * w.s_out[s];
            v[bottom + s] += dt * w.s_in[s];
        }
        // x lines
        for k in 0..nz {
            let row = k * nx..(k + 1) * nx;
            let (lo, inv, cp) = (&w.lo[0][row.clone()], &w.inv[0][row.clone()], &w.cp[0][row]);
            for j in 0..nx {
                let c0 = (k * nx + j) * nx;
                let (x, a) = (&mut v[c0..c0 + nx], &lx[c0..c0 + nx]);
                x[0] = (x[0] - th * a[0]) * inv[0];
                for i in 1..nx {
                    x[i] = (x[i] - th * a[i] - lo[i] * x[i - 1]) * inv[i];
                }
                for i in (0..nx - 1).rev() {
                    x[i] -= cp[i] * x[i + 1];
                }
            }
        }
        // y lines: the rows of a layer together (a row is contiguous)
        for k in 0..nz {
            let (lo, inv, cp) = (&w.lo[1][k * nx..], &w.inv[1][k * nx..], &w.cp[1][k * nx..]);
            let layer = &mut v[k * plane..(k + 1) * plane];
            let a = &ly[k * plane..(k + 1) * plane];
            for j in 0..nx {
                let (done, rest) = layer.split_at_mut(j * nx);
                let x = &mut rest[..nx];
                let aj = &a[j * nx..(j + 1) * nx];
                if j == 0 {
                    for i in 0..nx {
                        x[i] = (x[i] - th * aj[i]) * inv[0];
                    }
                } else {
                    let prev = &done[(j - 1) * nx..];
                    for i in 0..nx {
                        x[i] = (x[i] - th * aj[i] - lo[j] * prev[i]) * inv[j];
                    }
                }
            }
            for j in (0..nx - 1).rev() {
                let (x, next) = layer[j * nx..(j + 2) * nx].split_at_mut(nx);
                for i in 0..nx {
                    x[i] -= cp[j] * next[i];
                }
            }
        }
        // z lines: the planes together; the ends' diagonals differ per line (the faces)
        let zc = &mut w.zc;
        for k in 0..nz {
            let (lo, up) = (-th * self.up[k], -th * self.down[k]);
            let diag = 1.0 + th * (self.up[k] + self.down[k]);
            let (done, rest) = v.split_at_mut(k * plane);
            let x = &mut rest[..plane];
            let a = &lz[k * plane..(k + 1) * plane];
            let (zdone, zrest) = zc.split_at_mut(k * plane);
            let z = &mut zrest[..plane];
            for s in 0..plane {
                let mut m = diag;
                if k == 0 {
                    m += th * w.b_out[s];
                }
                if k == nz - 1 {
                    m += th * w.b_in[s];
                }
                let mut r = x[s] - th * a[s];
                if k > 0 {
                    m -= lo * zdone[(k - 1) * plane + s];
                    r -= lo * done[(k - 1) * plane + s];
                }
                let inv = 1.0 / m;
                z[s] = up * inv;
                x[s] = r * inv;
            }
        }
        for k in (0..nz - 1).rev() {
            let (x, next) = v[k * plane..(k + 2) * plane].split_at_mut(plane);
            let z = &zc[k * plane..(k + 1) * plane];
            for s in 0..plane {
                x[s] -= z[s] * next[s];
            }
        }
        std::mem::swap(&mut self.t, &mut w.v);
        self.work = w;
        self.time += dt;
    }

    /// The camera's reading of a face field at its pixels: cubic (Lagrange,
    /// the four nearest cell centres) along x and y, the field's mirror
    /// images across the planes of symmetry among them; held beyond the last
    /// centre. A second-order field sampled linearly between centres would
    /// add h^2/8 of its curvature, degrees at a spot's peak.
    pub fn sample(&self, field: &[f64], pixels: &[Pixel]) -> Vec<f64> {
        let nx = self.nx as isize;
        let centre = |m: isize| -> f64 {
            // m < 0: the mirror image of cell -m - 1
            let c = |i: usize| 0.5 * (self.xe[i] + self.xe[i + 1]);
            if m < 0 { -c((-m - 1) as usize) } else { c(m as usize) }
        };
        let cell = |m: isize| -> usize { if m < 0 { (-m - 1) as usize } else { m as usize } };
        let weights = |x: f64| -> ([usize; 4], [f64; 4]) {
            let x = x.abs();
            if x >= centre(nx - 1) {
                return ([self.nx - 1; 4], [1.0, 0.0, 0.0, 0.0]);
            }
            // the interval [centre(i), centre(i + 1)) holding x, i from -1
            let mut i = (0..nx).find(|&m| centre(m) > x).unwrap() - 1;
            i = i.clamp(-1, nx - 2);
            let first = (i - 1).clamp(-2, nx - 4);
            let nodes: [isize; 4] = [first, first + 1, first + 2, first + 3];
            let mut w = [1.0; 4];
            for (a, &ma) in nodes.iter().enumerate() {
                for &mb in nodes.iter().filter(|&&mb| mb != ma) {
                    w[a] *= (x - centre(mb)) / (centre(ma) - centre(mb));
                }
            }
            (nodes.map(cell), w)
        };
        pixels
            .iter()
            .map(|p| {
                let (ix, wx) = weights(p.x);
                let (iy, wy) = weights(p.y);
                let mut v = 0.0;
                for (&j, &b) in iy.iter().zip(&wy) {
                    for (&i, &a) in ix.iter().zip(&wx) {
                        v += a * b * field[j * self.nx + i];
                    }
                }
                v
            })
            .collect()
    }

    /// Runs the experiment: each camera's frames at its frame times,
    /// frame-major, pixels in order. The steps are cut so that every frame
    /// time and the laser's on and off times are step ends.
    pub fn run(&mut self) -> Vec<Vec<f64>> {
        let cfg = self.cfg.clone();
        let mut marks: Vec<f64> = vec![cfg.laser.on, cfg.laser.off, cfg.duration];
        marks.extend(cfg.cameras.iter().flat_map(|c| c.times.iter().copied()));
        marks.retain(|&m| m > 0.0 && m <= cfg.duration);
        marks.sort_by(f64::total_cmp);
        marks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let mut frames: Vec<Vec<f64>> = cfg.cameras.iter().map(|c| Vec::with_capacity(c.times.len() * c.pixels.len())).collect();
        let mut next: Vec<usize> = vec![0; cfg.cameras.len()];
        let record = |me: &Self, frames: &mut Vec<Vec<f64>>, next: &mut Vec<usize>| {
            for (c, cam) in cfg.cameras.iter().enumerate() {
                while next[c] < cam.times.len() && (cam.times[next[c]] - me.time).abs() < 1e-9 {
                    frames[c].extend(me.sample(&me.face_field(cam.face), &cam.pixels));
                    next[c] += 1;
                }
            }
        };
        record(self, &mut frames, &mut next);
        let switches = [0.0, cfg.laser.on, cfg.laser.off];
        for &mark in &marks {
            while mark - self.time > 1e-9 {
                // after a switch of the laser the field changes fastest: the steps start
                // at dt / 32 and double up to dt (second order is kept; the jump is resolved)
                let since = switches.iter().map(|s| self.time - s).filter(|d| *d >= -1e-12).fold(f64::INFINITY, f64::min);
                let ramp = RAMP_FIRST * cfg.dt + since;
                let h = cfg.dt.min(ramp).min(mark - self.time);
                // a sliver left before the mark goes into this step
                let h = if mark - self.time - h < 1e-6 * cfg.dt { mark - self.time } else { h };
                self.step(h);
            }
            self.time = mark; // no drift between marks
            record(self, &mut frames, &mut next);
        }
        frames
    }
}

#[cfg(test)]
mod tests;
