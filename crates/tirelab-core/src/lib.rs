//! tirelab-core: the physics of tirelab, with no I/O.
//!
//! SI units throughout (m, s, N, Pa, K, rad). Bad parameters are rejected
//! when a model is built, with an error naming the offending key.

/// A record of named f64 values: the struct, the names its fields carry
/// outside the core (`NAMES`, in field order) and `as_array` in that order,
/// all from one list.
macro_rules! named_record {
    ($(#[$meta:meta])* pub struct $name:ident { $( $(#[$fmeta:meta])* $field:ident: $label:literal ),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: f64, )*
        }

        impl $name {
            pub const NAMES: &'static [&'static str] = &[$( $label, )*];

            pub fn as_array(&self) -> [f64; Self::NAMES.len()] {
                [$( self.$field, )*]
            }

            /// The record from its values in the order of `NAMES`.
            pub fn from_array(v: [f64; Self::NAMES.len()]) -> Self {
                let [$( $field, )*] = v;
                Self { $( $field, )* }
            }
        }
    };
}

pub mod characterization;
pub mod contract;
pub mod geometry;
pub mod inputs;
pub mod mechanics;
pub mod patch;
pub mod thermal;
pub mod tire;
pub mod vehicle;

pub use inputs::{InputError, Inputs, Sample, INPUT_CHANNELS};
pub use thermal::{Outputs, ThermalConfig, ThermalModel};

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

/// What `Outputs::patch` holds per row, in order.
pub const PATCH_NAMES: [&str; 4] = ["length", "width", "area", "y_centre"];
