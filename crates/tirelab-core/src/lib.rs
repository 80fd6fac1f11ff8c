//! tirelab-core: the physics of tirelab, with no I/O.
//!
//! SI units throughout (m, s, N, Pa, K, rad). Bad parameters are rejected
//! when a model is built, with an error naming the offending key.

pub mod brush;
pub mod config;
pub mod convection;
pub mod coupled;
pub mod exposure;
pub mod fastmath;
pub mod material;
pub mod mf;
pub mod patch;
pub mod solver;


pub use config::ThermalConfig;
pub use solver::{Inputs, Outputs, Sample, ThermalModel};

/// A parameter that cannot build a model; `key` is its dotted path.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{key}: {message}")]
pub struct ConfigError {
    pub key: String,
    pub message: String,
}

impl ConfigError {
    pub fn new(key: &str, message: &str) -> Self {
        Self { key: key.to_string(), message: message.to_string() }
    }
}

/// A problem met while stepping, at simulated time `t`.
#[derive(Debug, Clone, thiserror::Error)]
#[error("t = {t:.4} s: {message}")]
pub struct StepError {
    pub t: f64,
    pub message: String,
}

/// Number of named layers of the tire stack.
pub const N_LAYERS: usize = 6;
/// Layer names, from the tread surface inwards.
pub const LAYER_NAMES: [&str; N_LAYERS] =
    ["tread_surface", "tread_core", "tread_base", "belt", "plies", "inner_liner"];
