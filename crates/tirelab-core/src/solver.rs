//! Finite-volume thermal model of the layered tire band and its inner air.
//!
//! Grid: ribs (lateral, left shoulder first) x sectors (circumferential) x
//! radial nodes (tread surface inwards); one cell per node, state stored as
//! volumetric enthalpy. Each step is backward Euler, split into a radial, a
//! lateral and a circumferential sweep (each a tridiagonal solve, the last
//! one cyclic), with conductivity and heat capacity taken at the start of the
//! step. The enthalpy update uses exactly the fluxes of the linear solves, so
//! stored energy changes by the time integral of the sources and boundary
//! fluxes to round-off, whatever dt.

use std::f64::consts::PI;

use crate::config::{OutsideConvection, ThermalConfig};
use crate::convection::cylinder_h;
use crate::exposure::sector_overlaps;
use crate::material::Enthalpy;
use crate::{tridiag, ConfigError, StepError, N_LAYERS};

/// Gas constant of dry air, J/(kg K), and its cv.
const R_AIR: f64 = 287.05;
const CV_AIR: f64 = 718.0;

/// The tire inputs at one instant, SI units (Table 2 of the thermoRIDE paper).
#[derive(Debug, Clone, Copy, Default)]
pub struct Sample {
    pub fz: f64,
    pub fx: f64,
    pub fy: f64,
    pub vx: f64,
    pub vy: f64,
    pub slip_ratio: f64,
    pub slip_angle: f64,
    pub omega: f64,
    pub camber: f64,
    pub t_air: f64,
    pub t_track: f64,
}

/// A time series of inputs as columns, sampled at increasing times `t`.
pub struct Inputs<'a> {
    pub t: &'a [f64],
    pub channels: [&'a [f64]; 11],
}

impl Inputs<'_> {
    /// Linear interpolation at time `t` (held at the ends); `cursor` speeds up
    /// monotone queries.
    fn at(&self, t: f64, cursor: &mut usize) -> Sample {
        let ts = self.t;
        let n = ts.len();
        while *cursor + 2 < n && ts[*cursor + 1] <= t {
            *cursor += 1;
        }
        let i = *cursor;
        let w = if n < 2 { 0.0 } else { ((t - ts[i]) / (ts[i + 1] - ts[i])).clamp(0.0, 1.0) };
        let v = |c: usize| {
            let x = self.channels[c];
            if n < 2 { x[0] } else { x[i] + w * (x[i + 1] - x[i]) }
        };
        Sample {
            fz: v(0),
            fx: v(1),
            fy: v(2),
            vx: v(3),
            vy: v(4),
            slip_ratio: v(5),
            slip_angle: v(6),
            omega: v(7),
            camber: v(8),
            t_air: v(9),
            t_track: v(10),
        }
    }
}

/// Cumulative energies since the start, J. Heat into the tire is positive.
#[derive(Debug, Clone, Copy, Default)]
pub struct Energy {
    pub stored: f64,
    pub friction: f64,
    pub strain_energy_loss: f64,
    pub road_conduction: f64,
    pub outside_convection: f64,
    /// Inner air to inner liner (internal when the inner air is modelled).
    pub inside_convection: f64,
}

impl Energy {
    pub const NAMES: [&'static str; 6] =
        ["stored", "friction", "strain_energy_loss", "road_conduction", "outside_convection", "inside_convection"];

    fn as_array(&self) -> [f64; 6] {
        [self.stored, self.friction, self.strain_energy_loss, self.road_conduction, self.outside_convection, self.inside_convection]
    }
}

/// Recorded results, row-major per output instant.
#[derive(Debug, Default)]
pub struct Outputs {
    pub t: Vec<f64>,
    /// Volume-weighted mean temperature per layer, K (6 per row).
    pub layers: Vec<f64>,
    /// Mean temperature per rib and layer, K (ribs x 6 per row).
    pub ribs: Vec<f64>,
    pub inner_air_temperature: Vec<f64>,
    pub inner_air_pressure: Vec<f64>,
    /// Cumulative energies (Energy::NAMES, 6 per row).
    pub energy: Vec<f64>,
    /// Contact-patch geometry per row: length, width, area, y_centre (0 in the air).
    pub patch: Vec<f64>,
}

pub struct ThermalModel {
    cfg: ThermalConfig,
    ny: usize,
    nz: usize,
    ns: usize,
    circumference: f64,
    dx: f64,
    dy: Vec<f64>,
    /// Rib edges, y positive to the left, from the left shoulder.
    y_edges: Vec<f64>,
    dz: Vec<f64>,
    node_layer: Vec<usize>,
    materials: Vec<Enthalpy>,
    sel_weights: [f64; N_LAYERS],
    layer_thickness: [f64; N_LAYERS],
    /// State: volumetric enthalpy and temperature per cell, index (rib, sector, node).
    h: Vec<f64>,
    temp: Vec<f64>,
    // Work arrays, allocated once.
    cap: Vec<f64>,
    cond: Vec<f64>,
    lin: Vec<f64>,
    ta: Vec<f64>,
    tb: Vec<f64>,
    tc: Vec<f64>,
    td: Vec<f64>,
    tu: Vec<f64>,
    ts: Vec<f64>,
    overlap_s: Vec<f64>,
    share_y: Vec<f64>,
    air_mass: f64,
    air_temperature: f64,
    patch_u: f64,
    time: f64,
    energy: Energy,
    stored0: f64,
    last_patch: [f64; 4],
}

impl ThermalModel {
    pub fn new(cfg: ThermalConfig, t0: f64) -> Result<Self, ConfigError> {
        cfg.validate()?;
        if cfg.sectors == 2 {
            return Err(ConfigError::new("sectors", "use 1 (averaged) or at least 3 sectors"));
        }
        let ny = cfg.rib_widths.len();
        let ns = cfg.sectors;
        let mut dz = Vec::new();
        let mut node_layer = Vec::new();
        let mut layer_thickness = [0.0; N_LAYERS];
        for (i, l) in cfg.layers.iter().enumerate() {
            layer_thickness[i] = l.thickness;
            for _ in 0..l.nodes {
                dz.push(l.thickness / l.nodes as f64);
                node_layer.push(i);
            }
        }
        let nz = dz.len();
        let circumference = 2.0 * PI * cfg.geometry.unloaded_radius;
        let half = 0.5 * cfg.geometry.tread_width;
        let mut y_edges = vec![half];
        for w in &cfg.rib_widths {
            let last = *y_edges.last().unwrap();
            y_edges.push(last - w);
        }
        let materials: Vec<Enthalpy> = cfg.layers.iter().map(|l| Enthalpy::new(&l.material)).collect();
        let mut sel_weights = [0.0; N_LAYERS];
        if let Some(s) = &cfg.strain_energy_loss {
            let total: f64 = s.layer_weights.iter().sum();
            for i in 0..N_LAYERS {
                sel_weights[i] = s.layer_weights[i] / total;
            }
        }
        let n = ny * ns * nz;
        let mut h = vec![0.0; n];
        for (i, hv) in h.iter_mut().enumerate() {
            *hv = materials[node_layer[i % nz]].enthalpy(cfg.initial_temperature);
        }
        let a = &cfg.inner_air;
        let air_mass = a.set_pressure_abs * a.volume / (R_AIR * a.set_temperature);
        let m = nz.max(ny).max(ns);
        let mut model = Self {
            dx: circumference / ns as f64,
            dy: cfg.rib_widths.clone(),
            air_temperature: cfg.initial_air_temperature,
            temp: vec![cfg.initial_temperature; n],
            cfg,
            ny,
            nz,
            ns,
            circumference,
            y_edges,
            dz,
            node_layer,
            materials,
            sel_weights,
            layer_thickness,
            h,
            cap: vec![0.0; n],
            cond: vec![0.0; n],
            lin: vec![0.0; n],
            ta: vec![0.0; m],
            tb: vec![0.0; m],
            tc: vec![0.0; m],
            td: vec![0.0; m],
            tu: vec![0.0; m],
            ts: vec![0.0; m],
            overlap_s: vec![0.0; ns],
            share_y: vec![0.0; ny],
            air_mass,
            patch_u: 0.0,
            time: t0,
            energy: Energy::default(),
            stored0: 0.0,
            last_patch: [0.0; 4],
        };
        model.stored0 = model.stored_energy();
        Ok(model)
    }

    #[inline]
    fn idx(&self, j: usize, s: usize, k: usize) -> usize {
        (j * self.ns + s) * self.nz + k
    }

    fn cell_volume(&self, j: usize, k: usize) -> f64 {
        self.dx * self.dy[j] * self.dz[k]
    }

    /// Heat content of the tire (and of the inner air unless it is held
    /// fixed), J, relative to each material's reference temperature.
    pub fn stored_energy(&self) -> f64 {
        let mut e = 0.0;
        for j in 0..self.ny {
            for s in 0..self.ns {
                for k in 0..self.nz {
                    e += self.h[self.idx(j, s, k)] * self.cell_volume(j, k);
                }
            }
        }
        if !self.cfg.inner_air.fixed_temperature {
            e += self.air_mass * CV_AIR * self.air_temperature;
        }
        e
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn shape(&self) -> (usize, usize, usize) {
        (self.ny, self.ns, self.nz)
    }

    /// Cell temperatures, K, index (rib, sector, node).
    pub fn temperatures(&self) -> &[f64] {
        &self.temp
    }

    /// Depth of each radial node centre below the tread surface, m.
    pub fn node_depths(&self) -> Vec<f64> {
        let mut z = 0.0;
        self.dz.iter().map(|d| { let c = z + 0.5 * d; z += d; c }).collect()
    }

    pub fn node_layers(&self) -> &[usize] {
        &self.node_layer
    }

    pub fn rib_centres(&self) -> Vec<f64> {
        self.y_edges.windows(2).map(|e| 0.5 * (e[0] + e[1])).collect()
    }

    pub fn inner_air_temperature(&self) -> f64 {
        self.air_temperature
    }

    /// Absolute inner air pressure from the ideal gas at constant volume, Pa.
    pub fn inner_air_pressure(&self) -> f64 {
        self.air_mass * R_AIR * self.air_temperature / self.cfg.inner_air.volume
    }

    pub fn energy(&self) -> Energy {
        Energy { stored: self.stored_energy() - self.stored0, ..self.energy }
    }

    /// Stored-energy change minus the integral of all external sources, J.
    pub fn energy_residual(&self) -> f64 {
        let e = self.energy();
        let mut external = e.friction + e.strain_energy_loss + e.road_conduction + e.outside_convection;
        if self.cfg.inner_air.fixed_temperature {
            external += e.inside_convection;
        }
        e.stored - external
    }

    fn mean_surface_temperature(&self) -> f64 {
        let (mut sum, mut w) = (0.0, 0.0);
        for j in 0..self.ny {
            for s in 0..self.ns {
                sum += self.temp[self.idx(j, s, 0)] * self.dy[j];
                w += self.dy[j];
            }
        }
        sum / w
    }

    /// Advances the model by one step of dt under the inputs `u`.
    pub fn step(&mut self, u: &Sample) -> Result<(), StepError> {
        let dt = self.cfg.dt;
        let (ny, ns, nz) = (self.ny, self.ns, self.nz);
        let err = |t: f64, m: String| StepError { t, message: m };
        let p_gauge = self.inner_air_pressure() - self.cfg.inner_air.ambient_pressure;

        // Contact patch, its lateral shares over the ribs and mean overlaps with the sectors.
        let patch = self.cfg.patch.evaluate(u.fz, p_gauge, u.camber).map_err(|m| err(self.time, m))?;
        let du = u.omega * self.cfg.geometry.unloaded_radius * dt;
        let mut area_density = 0.0;
        let mut patch_length = 1.0;
        let mut patch_width = 0.0;
        self.last_patch = [0.0; 4];
        if let Some(p) = patch {
            let w = self.cfg.geometry.tread_width;
            let b = p.width.min(w);
            let yc = p.y_centre.clamp(-0.5 * w + 0.5 * b, 0.5 * w - 0.5 * b);
            for j in 0..ny {
                let (hi, lo) = (self.y_edges[j], self.y_edges[j + 1]);
                self.share_y[j] = ((yc + 0.5 * b).min(hi) - (yc - 0.5 * b).max(lo)).max(0.0) / b;
            }
            let l = p.length.min(0.5 * self.circumference);
            sector_overlaps(self.patch_u, du, l, self.circumference, &mut self.overlap_s);
            patch_length = l;
            patch_width = b;
            area_density = (p.area / (l * b)).min(1.0);
            self.last_patch = [l, b, area_density * l * b, yc];
        } else {
            self.share_y.iter_mut().for_each(|x| *x = 0.0);
            self.overlap_s.iter_mut().for_each(|x| *x = 0.0);
        }
        self.patch_u = (self.patch_u + du).rem_euclid(self.circumference);
        let in_contact = patch.is_some();

        // Heat generation, W.
        let friction_power = match (&self.cfg.friction, in_contact) {
            (Some(f), true) => {
                let slide_x = (u.slip_ratio * u.vx).abs();
                let slide_y = (u.slip_angle.tan() * u.vx).abs();
                f.share_to_tire * ((u.fx * slide_x).abs() + (u.fy * slide_y).abs())
            }
            _ => 0.0,
        };
        let sel_power = match (&self.cfg.strain_energy_loss, in_contact) {
            (Some(s), true) => {
                let v = u.vx.abs();
                let p_rel = (p_gauge / s.p_ref).max(0.05);
                let rolling = p_rel.powf(s.alpha) * (u.fz / s.fz_ref).powf(s.beta) * s.fz_ref * (s.a + s.b * v + s.c * v * v)
                    * v
                    * (1.0 + s.camber_gain * u.camber.sin().powi(2));
                let tangential = s.loss_factor * u.omega.abs() / (2.0 * PI)
                    * (u.fx * u.fx / (2.0 * s.stiffness_x) + u.fy * u.fy / (2.0 * s.stiffness_y));
                rolling + tangential
            }
            _ => 0.0,
        };

        // Heat-exchange coefficients, W/(m^2 K).
        let h_out = match &self.cfg.outside_convection {
            Some(OutsideConvection::Constant { h }) => *h,
            Some(OutsideConvection::Correlation { scale }) => {
                scale
                    * cylinder_h(
                        u.vx,
                        2.0 * self.cfg.geometry.unloaded_radius,
                        self.mean_surface_temperature(),
                        u.t_air,
                        self.cfg.inner_air.ambient_pressure,
                    )
            }
            None => 0.0,
        };
        let h_road = self.cfg.road_conduction.as_ref().map_or(0.0, |r| r.conductance);
        let h_in = self.cfg.inside_convection.as_ref().map_or(0.0, |c| c.h0 + c.h1 * u.vx.abs().powf(c.exponent));

        // Properties at the start of the step; cap is the volumetric heat capacity.
        for i in 0..self.temp.len() {
            let layer = self.node_layer[i % nz];
            self.cap[i] = self.materials[layer].capacity(self.temp[i]);
            self.cond[i] = self.cfg.layers[layer].material.conductivity.at(self.temp[i]);
        }

        // Radial sweep, with all sources and boundary exchanges.
        let t_air_inner = self.air_temperature;
        let mut q_inner = 0.0; // W from the inner air into the liner, summed over columns
        let mut e_step = [0.0; 4]; // friction, sel, road, outside convection (W)
        let inv_l = 1.0 / patch_length;
        for j in 0..ny {
            for s in 0..ns {
                let base = self.idx(j, s, 0);
                let area = self.dx * self.dy[j];
                let weight = self.share_y[j] * self.overlap_s[s] * inv_l; // share of the patch over this column
                let contact = (area_density * self.share_y[j] * patch_width * self.overlap_s[s] / area).min(1.0);
                let g_road = h_road * contact * area;
                let g_out = h_out * (1.0 - contact) * area;
                let g_in = h_in * area;
                e_step[0] += friction_power * weight;
                for k in 0..nz {
                    let i = base + k;
                    let c = self.cap[i] * area * self.dz[k] / dt;
                    let layer = self.node_layer[k];
                    let sel = sel_power * self.sel_weights[layer] * self.dz[k] / self.layer_thickness[layer] * weight;
                    e_step[1] += sel;
                    let src = sel + if k == 0 { friction_power * weight } else { 0.0 };
                    let g_up = if k > 0 { area / (0.5 * self.dz[k - 1] / self.cond[i - 1] + 0.5 * self.dz[k] / self.cond[i]) } else { 0.0 };
                    let g_dn = if k + 1 < nz { area / (0.5 * self.dz[k] / self.cond[i] + 0.5 * self.dz[k + 1] / self.cond[i + 1]) } else { 0.0 };
                    self.ta[k] = -g_up;
                    self.tc[k] = -g_dn;
                    self.tb[k] = c + g_up + g_dn;
                    self.td[k] = c * self.temp[i] + src;
                    if k == 0 {
                        self.tb[k] += g_road + g_out;
                        self.td[k] += g_road * u.t_track + g_out * u.t_air;
                    }
                    if k + 1 == nz {
                        self.tb[k] += g_in;
                        self.td[k] += g_in * t_air_inner;
                    }
                }
                tridiag::solve(&self.ta[..nz], &self.tb[..nz], &self.tc[..nz], &mut self.td[..nz], &mut self.ts);
                self.lin[base..base + nz].copy_from_slice(&self.td[..nz]);
                e_step[2] += g_road * (u.t_track - self.td[0]);
                e_step[3] += g_out * (u.t_air - self.td[0]);
                q_inner += g_in * (t_air_inner - self.td[nz - 1]);
            }
        }

        // Lateral sweep across the ribs, per sector and node.
        if ny > 1 {
            for s in 0..ns {
                for k in 0..nz {
                    for j in 0..ny {
                        let i = self.idx(j, s, k);
                        let c = self.cap[i] * self.dx * self.dy[j] * self.dz[k] / dt;
                        let face = self.dx * self.dz[k];
                        let g_l = if j > 0 { let o = self.idx(j - 1, s, k); face / (0.5 * self.dy[j - 1] / self.cond[o] + 0.5 * self.dy[j] / self.cond[i]) } else { 0.0 };
                        let g_r = if j + 1 < ny { let o = self.idx(j + 1, s, k); face / (0.5 * self.dy[j] / self.cond[i] + 0.5 * self.dy[j + 1] / self.cond[o]) } else { 0.0 };
                        self.ta[j] = -g_l;
                        self.tc[j] = -g_r;
                        self.tb[j] = c + g_l + g_r;
                        self.td[j] = c * self.lin[i];
                    }
                    tridiag::solve(&self.ta[..ny], &self.tb[..ny], &self.tc[..ny], &mut self.td[..ny], &mut self.ts);
                    for j in 0..ny {
                        let i = self.idx(j, s, k);
                        self.lin[i] = self.td[j];
                    }
                }
            }
        }

        // Circumferential sweep around the tire (cyclic), per rib and node.
        if ns > 1 {
            for j in 0..ny {
                for k in 0..nz {
                    let face = self.dy[j] * self.dz[k];
                    for s in 0..ns {
                        let i = self.idx(j, s, k);
                        let o = self.idx(j, (s + 1) % ns, k);
                        let c = self.cap[i] * self.dx * self.dy[j] * self.dz[k] / dt;
                        // Conductance to the next sector; the previous one is filled by symmetry below.
                        let g = face / (0.5 * self.dx / self.cond[i] + 0.5 * self.dx / self.cond[o]);
                        self.tc[s] = -g;
                        self.tb[s] = c + g;
                        self.td[s] = c * self.lin[i];
                    }
                    for s in 0..ns {
                        let prev = (s + ns - 1) % ns;
                        self.ta[s] = self.tc[prev];
                        self.tb[s] -= self.tc[prev];
                    }
                    tridiag::solve_cyclic(&self.ta[..ns], &mut self.tb[..ns], &self.tc[..ns], &mut self.td[..ns], &mut self.tu[..ns], &mut self.ts);
                    for s in 0..ns {
                        let i = self.idx(j, s, k);
                        self.lin[i] = self.td[s];
                    }
                }
            }
        }

        // Enthalpy takes exactly the solved heat; temperature follows from it.
        for i in 0..self.temp.len() {
            let layer = self.node_layer[i % nz];
            self.h[i] += self.cap[i] * (self.lin[i] - self.temp[i]);
            self.temp[i] = self.materials[layer].temperature(self.h[i]);
        }

        // Inner air: lumped energy balance; heat leaving it is what entered the liner.
        if !self.cfg.inner_air.fixed_temperature {
            let heat_capacity = self.air_mass * CV_AIR;
            let g_total = h_in * self.dx * self.cfg.geometry.tread_width * ns as f64;
            if g_total * dt > heat_capacity {
                return Err(err(self.time, format!(
                    "dt = {dt} s is too large for the inner air exchange (needs dt < {:.3} s)", heat_capacity / g_total)));
            }
            self.air_temperature -= q_inner * dt / heat_capacity;
        }

        let e = &mut self.energy;
        e.friction += e_step[0] * dt;
        e.strain_energy_loss += e_step[1] * dt;
        e.road_conduction += e_step[2] * dt;
        e.outside_convection += e_step[3] * dt;
        e.inside_convection += q_inner * dt;
        self.time += dt;
        Ok(())
    }

    /// Runs `n_steps` steps on the input series, recording every
    /// `output_every` steps (and the initial state when `out` is empty).
    pub fn run(&mut self, inputs: &Inputs, n_steps: usize, output_every: usize, out: &mut Outputs) -> Result<(), StepError> {
        let mut cursor = 0;
        let every = output_every.max(1);
        if out.t.is_empty() {
            self.record(out);
        }
        for n in 1..=n_steps {
            let u = inputs.at(self.time + 0.5 * self.cfg.dt, &mut cursor);
            self.step(&u)?;
            if n % every == 0 {
                self.record(out);
            }
        }
        Ok(())
    }

    /// Pre-sizes `out` for `rows` more records, so that stepping does not allocate.
    pub fn reserve(&self, out: &mut Outputs, rows: usize) {
        out.t.reserve(rows);
        out.layers.reserve(rows * N_LAYERS);
        out.ribs.reserve(rows * N_LAYERS * self.ny);
        out.inner_air_temperature.reserve(rows);
        out.inner_air_pressure.reserve(rows);
        out.energy.reserve(rows * 6);
        out.patch.reserve(rows * 4);
    }

    fn record(&self, out: &mut Outputs) {
        let mut layer_sum = [0.0; N_LAYERS];
        let mut layer_w = [0.0; N_LAYERS];
        let row = out.ribs.len();
        out.ribs.resize(row + self.ny * N_LAYERS, 0.0);
        for j in 0..self.ny {
            let mut rib_sum = [0.0; N_LAYERS];
            let mut rib_w = [0.0; N_LAYERS];
            for s in 0..self.ns {
                for k in 0..self.nz {
                    let l = self.node_layer[k];
                    let t = self.temp[self.idx(j, s, k)];
                    rib_sum[l] += t * self.dz[k];
                    rib_w[l] += self.dz[k];
                }
            }
            for l in 0..N_LAYERS {
                out.ribs[row + j * N_LAYERS + l] = rib_sum[l] / rib_w[l];
                layer_sum[l] += rib_sum[l] * self.dy[j];
                layer_w[l] += rib_w[l] * self.dy[j];
            }
        }
        out.t.push(self.time);
        out.layers.extend((0..N_LAYERS).map(|l| layer_sum[l] / layer_w[l]));
        out.inner_air_temperature.push(self.air_temperature);
        out.inner_air_pressure.push(self.inner_air_pressure());
        out.energy.extend(self.energy().as_array());
        out.patch.extend(self.last_patch);
    }
}
