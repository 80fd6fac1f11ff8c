//! The laser experiment: a laminate of the tire's layers under the spot,
//! flat (the spot and the heated region, a few mm, are small against the
//! tire's radii), on a 3D finite-volume grid of one quarter of it (the spot
//! is centred: the planes x = 0 and y = 0 are planes of symmetry).
//!
//! - Conduction: rho c dT/dt = div(k grad T), each layer of constant rho c
//!   and conductivity, through the thickness (z) and in the plane (x, y; a
//!   layer with cords conducts differently along them), harmonic-mean face
//!   conductances. The far edges are adiabatic (the domain is chosen large
//!   against the heated region).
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
//!   Nicolson weighting): second order in dt, unconditionally stable.
//! - Cameras: the face temperature field at pixel positions (bilinear
//!   between cell centres, mirrored at the symmetry planes), at their frame
//!   times.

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
    /// In the plane, W/(m K) (default: `conductivity`).
    #[serde(default)]
    pub in_plane_conductivity: Option<f64>,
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
    /// Hz
    pub frame_rate: f64,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExperimentConfig {
    pub layers: Vec<ExperimentLayer>,
    /// Half the sample's side along x and y, m (the domain is 0..half_width).
    pub half_width: f64,
    /// In-plane cells along each of x and y over the half width.
    pub in_plane_cells: usize,
    /// Growth of the in-plane cells from the spot outwards (1: uniform).
    #[serde(default = "one")]
    pub in_plane_growth: f64,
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

fn one() -> f64 {
    1.0
}

fn positive(key: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(key, &format!("{v}: must be a positive number")))
    }
}

impl ExperimentConfig {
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
            if let Some(k) = l.in_plane_conductivity {
                positive(&key("in_plane_conductivity"), k)?;
            }
            if l.cells == 0 || l.cells > 200 {
                return Err(ConfigError::new(&key("cells"), "1 to 200"));
            }
        }
        positive("half_width", self.half_width)?;
        if self.in_plane_cells < 2 || self.in_plane_cells > 400 {
            return Err(ConfigError::new("in_plane_cells", "2 to 400"));
        }
        if !(self.in_plane_growth >= 1.0 && self.in_plane_growth <= 1.5) {
            return Err(ConfigError::new("in_plane_growth", &format!("{}: 1 to 1.5", self.in_plane_growth)));
        }
        let l = &self.laser;
        positive("laser.power", l.power)?;
        positive("laser.radius", l.radius)?;
        if !(l.absorptivity > 0.0 && l.absorptivity <= 1.0) {
            return Err(ConfigError::new("laser.absorptivity", &format!("{}: in (0, 1]", l.absorptivity)));
        }
        if l.radius >= self.half_width {
            return Err(ConfigError::new("laser.radius", &format!(
                "{} m: the spot is larger than the sample's half width {} m", l.radius, self.half_width)));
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
            positive(&format!("cameras.{i}.frame_rate"), c.frame_rate)?;
            if let Some(p) = c.pixels.iter().find(|p| !(p.x.abs() <= self.half_width && p.y.abs() <= self.half_width)) {
                return Err(ConfigError::new(&format!("cameras.{i}.pixels"), &format!(
                    "({}, {}) m is off the sample (half width {} m)", p.x, p.y, self.half_width)));
            }
        }
        Ok(())
    }
}

/// Cell edges from 0 to `half`, growing by `growth` from the first.
fn edges(half: f64, n: usize, growth: f64) -> Vec<f64> {
    let w: Vec<f64> = (0..n).map(|i| growth.powi(i as i32)).collect();
    let total: f64 = w.iter().sum();
    let mut e = vec![0.0];
    for wi in w {
        e.push(e.last().unwrap() + half * wi / total);
    }
    e[n] = half;
    e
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

/// Solves a tridiagonal system in place (Thomas; diagonally dominant here).
fn thomas(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &mut [f64], scratch: &mut [f64]) {
    let n = diag.len();
    scratch[0] = upper[0] / diag[0];
    rhs[0] /= diag[0];
    for i in 1..n {
        let m = diag[i] - lower[i] * scratch[i - 1];
        scratch[i] = upper[i] / m;
        rhs[i] = (rhs[i] - lower[i] * rhs[i - 1]) / m;
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= scratch[i] * rhs[i + 1];
    }
}

/// The experiment's grid, conductances and state.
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
    kxy: Vec<f64>,
    /// Per surface cell (x, y): absorbed laser power, W.
    laser: Vec<f64>,
    /// Per cell: rho c V, J/K. Conductances, W/K: between (i, j, k) and
    /// (i + 1, j, k) at ((k nx + j)(nx - 1) + i) (and, the grid and the
    /// conductivity being the same along y, between (i, j, k) and (i, j + 1,
    /// k) at ((k nx + i)(nx - 1) + j)); between (i, j, k) and (i, j, k + 1)
    /// at ((k nx + j) nx + i).
    capacity: Vec<f64>,
    g_plane: Vec<f64>,
    g_through: Vec<f64>,
    t: Vec<f64>,
    time: f64,
    work: Work,
}

/// What a step works in, allocated once.
#[derive(Default)]
struct Work {
    g_out: Vec<f64>,
    g_in: Vec<f64>,
    source: Vec<f64>,
    lx: Vec<f64>,
    ly: Vec<f64>,
    lz: Vec<f64>,
    v: Vec<f64>,
    lo: Vec<f64>,
    di: Vec<f64>,
    up: Vec<f64>,
    rhs: Vec<f64>,
    scratch: Vec<f64>,
}

impl LaserExperiment {
    pub fn new(cfg: ExperimentConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let nx = cfg.in_plane_cells;
        let xe = edges(cfg.half_width, nx, cfg.in_plane_growth);
        let (mut ze, mut cap, mut kz, mut kxy) = (vec![0.0], vec![], vec![], vec![]);
        for l in &cfg.layers {
            for _ in 0..l.cells {
                ze.push(ze.last().unwrap() + l.thickness / l.cells as f64);
                cap.push(l.heat_capacity);
                kz.push(l.conductivity);
                kxy.push(l.in_plane_conductivity.unwrap_or(l.conductivity));
            }
        }
        let nz = cap.len();
        let mut laser = vec![0.0; nx * nx];
        for j in 0..nx {
            for i in 0..nx {
                laser[j * nx + i] = laser_power(&cfg.laser, xe[i], xe[i + 1], xe[j], xe[j + 1]);
            }
        }
        let n = nx * nx * nz;
        let t = vec![cfg.initial_temperature; n];
        let width = |i: usize| xe[i + 1] - xe[i];
        let depth = |k: usize| ze[k + 1] - ze[k];
        let mut capacity = vec![0.0; n];
        let mut g_plane = vec![0.0; (nx - 1) * nx * nz];
        let mut g_through = vec![0.0; nx * nx * nz.saturating_sub(1)];
        for k in 0..nz {
            for j in 0..nx {
                for i in 0..nx {
                    capacity[(k * nx + j) * nx + i] = cap[k] * width(i) * width(j) * depth(k);
                    if i + 1 < nx {
                        // half cells in series: the same conductivity on both sides
                        g_plane[(k * nx + j) * (nx - 1) + i] = width(j) * depth(k) * kxy[k] / (0.5 * (width(i) + width(i + 1)));
                    }
                    if k + 1 < nz {
                        g_through[(k * nx + j) * nx + i] =
                            width(i) * width(j) / (0.5 * depth(k) / kz[k] + 0.5 * depth(k + 1) / kz[k + 1]);
                    }
                }
            }
        }
        let m = nx.max(nz);
        let work = Work {
            g_out: vec![0.0; nx * nx], g_in: vec![0.0; nx * nx], source: vec![0.0; n], lx: vec![0.0; n],
            ly: vec![0.0; n], lz: vec![0.0; n], v: vec![0.0; n], lo: vec![0.0; m], di: vec![0.0; m],
            up: vec![0.0; m], rhs: vec![0.0; m], scratch: vec![0.0; m],
        };
        Ok(Self { cfg, xe, ze, nx, nz, cap, kz, kxy, laser, capacity, g_plane, g_through, t, time: 0.0, work })
    }

    fn idx(&self, i: usize, j: usize, k: usize) -> usize {
        (k * self.nx + j) * self.nx + i
    }

    /// Total thickness, m.
    pub fn thickness(&self) -> f64 {
        *self.ze.last().unwrap()
    }

    /// The laser's absorbed power over the quarter, W (a quarter of the whole).
    pub fn quarter_power(&self) -> f64 {
        self.laser.iter().sum()
    }

    /// Temperatures, K: cell (i, j, k), k = 0 at the tread surface.
    pub fn temperatures(&self) -> &[f64] {
        &self.t
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The laser's on-share of [t0, t1].
    fn on_share(&self, t0: f64, t1: f64) -> f64 {
        let (on, off) = (self.cfg.laser.on, self.cfg.laser.off);
        ((t1.min(off) - t0.max(on)).max(0.0)) / (t1 - t0)
    }

    /// Per face cell (x, y): the Robin conductance per unit area to the
    /// ambient (convection and the secant radiation coefficient at the face
    /// temperature `ts`), W/(m^2 K).
    fn exchange(f: &FaceExchange, ts: f64) -> f64 {
        f.convection + f.emissivity * STEFAN_BOLTZMANN * (ts * ts + f.ambient * f.ambient) * (ts + f.ambient)
    }

    /// Face temperatures of the half-cell Robin condition at the face of
    /// cell (i, j, k_face): k (T_s - T_c)/(dz/2) balances the exchange and,
    /// on the outer face, the laser flux q: T_s = (q + H T_amb + g T_c) / (H + g).
    fn face_temperature(&self, i: usize, j: usize, face: Face, h: f64, share: f64) -> f64 {
        let (k, f) = match face {
            Face::Outer => (0, &self.cfg.outer),
            Face::Inner => (self.nz - 1, &self.cfg.inner),
        };
        let dz = self.ze[k + 1] - self.ze[k];
        let g = 2.0 * self.kz[k] / dz;
        let area = (self.xe[i + 1] - self.xe[i]) * (self.xe[j + 1] - self.xe[j]);
        let q = if face == Face::Outer { share * self.laser[j * self.nx + i] / area } else { 0.0 };
        (q + h * f.ambient + g * self.t[self.idx(i, j, k)]) / (h + g)
    }

    /// The face temperature field, K, one per (x, y) cell, laser as at `time`.
    pub fn face_field(&self, face: Face) -> Vec<f64> {
        let share = if self.time >= self.cfg.laser.on && self.time < self.cfg.laser.off { 1.0 } else { 0.0 };
        let f = if face == Face::Outer { &self.cfg.outer } else { &self.cfg.inner };
        let mut out = Vec::with_capacity(self.nx * self.nx);
        for j in 0..self.nx {
            for i in 0..self.nx {
                // the exchange coefficient at the face's own temperature: two fixed-point passes
                let mut ts = self.t[self.idx(i, j, if face == Face::Outer { 0 } else { self.nz - 1 })];
                for _ in 0..3 {
                    ts = self.face_temperature(i, j, face, Self::exchange(f, ts), share);
                }
                out.push(ts);
            }
        }
        out
    }

    /// One Douglas ADI step of `dt`.
    pub fn step(&mut self, dt: f64) {
        let (nx, nz) = (self.nx, self.nz);
        let share = self.on_share(self.time, self.time + dt);
        let mut w = std::mem::take(&mut self.work);
        // Face conductances cell centre -> ambient (the half cell and the film), W/K, and the
        // affine parts: the ambient, and the laser's share g/(h + g) that reaches the cell.
        w.source.fill(0.0);
        for j in 0..nx {
            for i in 0..nx {
                let area = (self.xe[i + 1] - self.xe[i]) * (self.xe[j + 1] - self.xe[j]);
                for (face, k) in [(Face::Outer, 0), (Face::Inner, nz - 1)] {
                    let f = if face == Face::Outer { &self.cfg.outer } else { &self.cfg.inner };
                    let c = self.idx(i, j, k);
                    let h = Self::exchange(f, self.face_temperature(i, j, face, Self::exchange(f, self.t[c]), share));
                    let g = 2.0 * self.kz[k] / (self.ze[k + 1] - self.ze[k]);
                    let gc = area * h * g / (h + g);
                    w.source[c] += gc * f.ambient;
                    if face == Face::Outer {
                        w.g_out[j * nx + i] = gc;
                        w.source[c] += share * self.laser[j * nx + i] * g / (h + g);
                    } else {
                        w.g_in[j * nx + i] = gc;
                    }
                }
            }
        }
        let gx = |i: usize, j: usize, k: usize| self.g_plane[(k * nx + j) * (nx - 1) + i];
        let gz = |i: usize, j: usize, k: usize| self.g_through[(k * nx + j) * nx + i];
        // A_d u for each direction, W (the faces' exchange in z).
        let u = &self.t;
        w.lx.fill(0.0);
        w.ly.fill(0.0);
        w.lz.fill(0.0);
        for k in 0..nz {
            for j in 0..nx {
                for i in 0..nx {
                    let c = self.idx(i, j, k);
                    if i + 1 < nx {
                        let d = gx(i, j, k) * (u[c + 1] - u[c]);
                        w.lx[c] += d;
                        w.lx[c + 1] -= d;
                    }
                    if j + 1 < nx {
                        let d = gx(j, i, k) * (u[c + nx] - u[c]);
                        w.ly[c] += d;
                        w.ly[c + nx] -= d;
                    }
                    if k + 1 < nz {
                        let d = gz(i, j, k) * (u[c + nx * nx] - u[c]);
                        w.lz[c] += d;
                        w.lz[c + nx * nx] -= d;
                    }
                }
            }
        }
        for s in 0..nx * nx {
            let bottom = (nz - 1) * nx * nx + s;
            w.lz[s] -= w.g_out[s] * u[s];
            w.lz[bottom] -= w.g_in[s] * u[bottom];
        }
        // Predictor: v = u + dt/C (A u + s); then per direction d, in turn,
        // (I - dt/2 C^-1 A_d) w = v - dt/2 C^-1 A_d u.
        for c in 0..u.len() {
            w.v[c] = u[c] + dt / self.capacity[c] * (w.lx[c] + w.ly[c] + w.lz[c] + w.source[c]);
        }
        let half = 0.5 * dt;
        let Work { lo, di, up, rhs, scratch, v, lx, ly, lz, g_out, g_in, .. } = &mut w;
        // x lines, then y lines, then z lines
        for pass in 0..3 {
            let (len, lines) = if pass < 2 { (nx, nx * nz) } else { (nz, nx * nx) };
            for line in 0..lines {
                let cell = |m: usize| match pass {
                    0 => line * nx + m,                                      // line = k nx + j
                    1 => (line / nx * nx + m) * nx + line % nx,              // line = k nx + i
                    _ => m * nx * nx + line,                                 // line = j nx + i
                };
                for m in 0..len {
                    let c = cell(m);
                    let r = half / self.capacity[c];
                    let (gl, gr, a) = match pass {
                        0 => {
                            let (j, k) = (line % nx, line / nx);
                            ((if m > 0 { gx(m - 1, j, k) } else { 0.0 }), (if m + 1 < nx { gx(m, j, k) } else { 0.0 }), lx[c])
                        }
                        1 => {
                            let (i, k) = (line % nx, line / nx);
                            ((if m > 0 { gx(m - 1, i, k) } else { 0.0 }), (if m + 1 < nx { gx(m, i, k) } else { 0.0 }), ly[c])
                        }
                        _ => {
                            let (i, j) = (line % nx, line / nx);
                            ((if m > 0 { gz(i, j, m - 1) } else { g_out[line] }),
                             (if m + 1 < nz { gz(i, j, m) } else { g_in[line] }), lz[c])
                        }
                    };
                    // the face exchange is on the diagonal only (its ambient is in the source)
                    lo[m] = if m > 0 { -r * gl } else { 0.0 };
                    up[m] = if m + 1 < len { -r * gr } else { 0.0 };
                    di[m] = 1.0 + r * (gl + gr);
                    rhs[m] = v[c] - r * a;
                }
                thomas(&lo[..len], &di[..len], &up[..len], &mut rhs[..len], &mut scratch[..len]);
                for m in 0..len {
                    v[cell(m)] = rhs[m];
                }
            }
        }
        std::mem::swap(&mut self.t, &mut w.v);
        self.work = w;
        self.time += dt;
    }

    /// The camera's reading of a face field at its pixels (bilinear between
    /// cell centres; mirrored at x = 0 and y = 0; held at the far edges).
    pub fn sample(&self, field: &[f64], pixels: &[Pixel]) -> Vec<f64> {
        let centres: Vec<f64> = (0..self.nx).map(|i| 0.5 * (self.xe[i] + self.xe[i + 1])).collect();
        let locate = |x: f64| -> (usize, usize, f64) {
            let x = x.abs();
            if x <= centres[0] {
                return (0, 0, 0.0); // within the first half cell: mirrored, the field is flat at 0
            }
            if x >= centres[self.nx - 1] {
                return (self.nx - 1, self.nx - 1, 0.0);
            }
            let i = centres.partition_point(|&c| c <= x) - 1;
            (i, i + 1, (x - centres[i]) / (centres[i + 1] - centres[i]))
        };
        pixels
            .iter()
            .map(|p| {
                let (i0, i1, fx) = locate(p.x);
                let (j0, j1, fy) = locate(p.y);
                let at = |i: usize, j: usize| field[j * self.nx + i];
                (1.0 - fy) * ((1.0 - fx) * at(i0, j0) + fx * at(i1, j0)) + fy * ((1.0 - fx) * at(i0, j1) + fx * at(i1, j1))
            })
            .collect()
    }

    /// Runs the experiment: each camera's frames (frame k at k / rate, from
    /// 0 to the duration), frame-major, pixels in order; the steps are cut so
    /// that every frame time and the laser's on and off times are step ends.
    pub fn run(&mut self) -> Vec<Vec<f64>> {
        let cfg = self.cfg.clone();
        let mut marks: Vec<f64> = vec![cfg.laser.on, cfg.laser.off, cfg.duration];
        for c in &cfg.cameras {
            let frames = (cfg.duration * c.frame_rate + 1e-9).floor() as usize;
            marks.extend((0..=frames).map(|f| f as f64 / c.frame_rate));
        }
        marks.retain(|&m| m >= 0.0 && m <= cfg.duration + 1e-12);
        marks.sort_by(|a, b| a.partial_cmp(b).unwrap());
        marks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let mut frames: Vec<Vec<f64>> = vec![vec![]; cfg.cameras.len()];
        let mut next: Vec<usize> = vec![0; cfg.cameras.len()];
        let record = |me: &Self, frames: &mut Vec<Vec<f64>>, next: &mut Vec<usize>| {
            for (c, cam) in cfg.cameras.iter().enumerate() {
                let due = next[c] as f64 / cam.frame_rate;
                if (due - me.time).abs() < 1e-9 && due <= cfg.duration + 1e-9 {
                    frames[c].extend(me.sample(&me.face_field(cam.face), &cam.pixels));
                    next[c] += 1;
                }
            }
        };
        record(self, &mut frames, &mut next);
        for &mark in &marks {
            while mark - self.time > 1e-9 {
                let h = cfg.dt.min(mark - self.time);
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
