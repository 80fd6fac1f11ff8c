//! Temperature-dependent material properties and the enthalpy they imply.

use serde::Deserialize;

use crate::ConfigError;

/// A property as a function of temperature: points (K, value), linearly
/// interpolated, constant beyond the ends.
#[derive(Debug, Clone, Deserialize)]
pub struct PropertyTable {
    pub temperature: Vec<f64>,
    pub value: Vec<f64>,
}

impl PropertyTable {
    pub fn constant(value: f64) -> Self {
        Self { temperature: vec![293.15], value: vec![value] }
    }

    fn validate(&self, what: &str) -> Result<(), ConfigError> {
        let bad = |msg: &str| Err(ConfigError::new(what, msg));
        if self.temperature.is_empty() || self.temperature.len() != self.value.len() {
            return bad("needs as many temperatures as values, at least one");
        }
        if self.temperature.windows(2).any(|w| !(w[1] > w[0])) {
            return bad("temperatures must increase strictly");
        }
        if self.value.iter().chain(&self.temperature).any(|v| !v.is_finite() || *v <= 0.0) {
            return bad("temperatures (K) and values must be finite and positive");
        }
        Ok(())
    }

    /// Linear interpolation, constant beyond the ends.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let (ts, vs) = (&self.temperature, &self.value);
        let n = ts.len();
        if t <= ts[0] {
            return vs[0];
        }
        if t >= ts[n - 1] {
            return vs[n - 1];
        }
        let i = ts.partition_point(|&x| x <= t) - 1;
        vs[i] + (vs[i + 1] - vs[i]) * (t - ts[i]) / (ts[i + 1] - ts[i])
    }
}

/// A solid: density, specific heat c(T) and conductivity k(T).
#[derive(Debug, Clone, Deserialize)]
pub struct Material {
    pub density: f64,
    pub specific_heat: PropertyTable,
    pub conductivity: PropertyTable,
}

impl Material {
    pub fn validate(&self, what: &str) -> Result<(), ConfigError> {
        if !(self.density.is_finite() && self.density > 0.0) {
            return Err(ConfigError::new(&format!("{what}.density"), "must be positive"));
        }
        self.specific_heat.validate(&format!("{what}.specific_heat"))?;
        self.conductivity.validate(&format!("{what}.conductivity"))
    }
}

/// Volumetric enthalpy h(T) = rho * integral of c from T0 (the first table
/// point), exact for a piecewise-linear c(T), and its inverse. Storing
/// enthalpy rather than temperature makes the solver conserve energy to
/// round-off even though c depends on T.
#[derive(Debug, Clone)]
pub struct Enthalpy {
    rho: f64,
    t: Vec<f64>,
    c: Vec<f64>,
    h: Vec<f64>,
}

impl Enthalpy {
    pub fn new(m: &Material) -> Self {
        let (t, c) = (m.specific_heat.temperature.clone(), m.specific_heat.value.clone());
        let mut h = vec![0.0; t.len()];
        for i in 1..t.len() {
            h[i] = h[i - 1] + m.density * 0.5 * (c[i - 1] + c[i]) * (t[i] - t[i - 1]);
        }
        Self { rho: m.density, t, c, h }
    }

    /// Volumetric heat capacity rho*c(T), J/(m^3 K).
    #[inline]
    pub fn capacity(&self, temp: f64) -> f64 {
        let n = self.t.len();
        if temp <= self.t[0] {
            return self.rho * self.c[0];
        }
        if temp >= self.t[n - 1] {
            return self.rho * self.c[n - 1];
        }
        let i = self.t.partition_point(|&x| x <= temp) - 1;
        self.rho * (self.c[i] + (self.c[i + 1] - self.c[i]) * (temp - self.t[i]) / (self.t[i + 1] - self.t[i]))
    }

    /// h(T), J/m^3.
    pub fn enthalpy(&self, temp: f64) -> f64 {
        let n = self.t.len();
        if temp <= self.t[0] {
            return self.rho * self.c[0] * (temp - self.t[0]);
        }
        if temp >= self.t[n - 1] {
            return self.h[n - 1] + self.rho * self.c[n - 1] * (temp - self.t[n - 1]);
        }
        let i = self.t.partition_point(|&x| x <= temp) - 1;
        let tau = temp - self.t[i];
        let slope = (self.c[i + 1] - self.c[i]) / (self.t[i + 1] - self.t[i]);
        self.h[i] + self.rho * (self.c[i] * tau + 0.5 * slope * tau * tau)
    }

    /// T(h), the inverse of `enthalpy`.
    pub fn temperature(&self, h: f64) -> f64 {
        let n = self.t.len();
        if h <= 0.0 {
            return self.t[0] + h / (self.rho * self.c[0]);
        }
        if h >= self.h[n - 1] {
            return self.t[n - 1] + (h - self.h[n - 1]) / (self.rho * self.c[n - 1]);
        }
        let i = self.h.partition_point(|&x| x <= h) - 1;
        let dh = (h - self.h[i]) / self.rho;
        let slope = (self.c[i + 1] - self.c[i]) / (self.t[i + 1] - self.t[i]);
        // Root of c_i*tau + slope*tau^2/2 = dh, in the form without cancellation.
        let tau = 2.0 * dh / (self.c[i] + (self.c[i] * self.c[i] + 2.0 * slope * dh).sqrt());
        self.t[i] + tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rubber() -> Material {
        Material {
            density: 1100.0,
            specific_heat: PropertyTable { temperature: vec![273.0, 373.0, 423.0], value: vec![1400.0, 1900.0, 2000.0] },
            conductivity: PropertyTable::constant(0.25),
        }
    }

    #[test]
    fn table_interpolates_and_holds_ends() {
        let p = PropertyTable { temperature: vec![300.0, 400.0], value: vec![1.0, 3.0] };
        assert_eq!(p.at(250.0), 1.0);
        assert_eq!(p.at(350.0), 2.0);
        assert_eq!(p.at(500.0), 3.0);
    }

    #[test]
    fn enthalpy_inverts_and_differentiates_to_capacity() {
        let e = Enthalpy::new(&rubber());
        for &t in &[200.0, 273.0, 300.0, 373.0, 400.0, 500.0] {
            let back = e.temperature(e.enthalpy(t));
            assert!((back - t).abs() < 1e-9, "{t} -> {back}");
            let d = 1e-4;
            let dh = (e.enthalpy(t + d) - e.enthalpy(t - d)) / (2.0 * d);
            assert!((dh - e.capacity(t)).abs() / dh < 1e-6);
        }
    }

    #[test]
    fn rejects_bad_tables() {
        let mut m = rubber();
        m.specific_heat.temperature = vec![300.0, 300.0, 400.0];
        assert!(m.validate("tread").is_err());
    }
}
