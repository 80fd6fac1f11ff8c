//! The JSON contract between the Python package and the core.
//!
//! Every structure the core deserializes denies unknown fields and, but for
//! the Magic Formula coefficients (a `.tir` file, whose missing coefficients
//! are 0 and scaling factors 1), has no implicit default: each key is given.
//! A switchable section is an `Option` that must be present, `null` when it
//! is off (`#[serde(deserialize_with = "present")]`, `#[schemars(with =
//! "Switch<T>")]`). Errors name the dotted key path from a root (`config`,
//! `coupled`, `brush`, `params`), e.g. `config.frictionn: unknown field`.
//!
//! The structures are exported as JSON Schema (`schemas`), so that the
//! Python side can prove its typed builders send exactly these names.

use std::borrow::Cow;
use std::marker::PhantomData;

use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer};

use crate::tire::CoupledConfig;
use crate::mechanics::brush::BrushParams;
use crate::mechanics::mf::MfParams;
use crate::thermal::ThermalConfig;
use crate::vehicle::bike::BikeConfig;
use crate::vehicle::wheels::WheelsConfig;
use crate::ConfigError;

/// Deserializes an `Option` field that must be present: `null` is `None`,
/// a missing key is an error (serde then has no default to fall back on).
pub fn present<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Option::<T>::deserialize(d)
}

/// The schema of a switchable section: `T` or null, and required.
pub struct Switch<T>(PhantomData<T>);

impl<T: JsonSchema> JsonSchema for Switch<T> {
    fn inline_schema() -> bool {
        true
    }

    fn schema_name() -> Cow<'static, str> {
        format!("Switch_{}", T::schema_name()).into()
    }

    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        // Option's schema (T or null); unlike Option, Switch is not optional,
        // so the field is listed as required.
        <Option<T>>::json_schema(generator)
    }
}

/// Parses `text` as a `T`, naming the offending key from `root` on error.
pub fn from_json<T: DeserializeOwned>(root: &str, text: &str) -> Result<T, ConfigError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| path_error(root, &e.path().to_string(), &e.inner().to_string()))?;
    de.end().map_err(|e| ConfigError::new(root, &strip_position(&e.to_string())))?;
    Ok(value)
}

/// serde_json appends " at line L column C" to its messages.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) if message[i..].contains(" column ") => message[..i].to_string(),
        _ => message.to_string(),
    }
}

/// The field name in a serde message "unknown field `x`, ..." or "missing field `x`".
fn quoted_field<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = message.strip_prefix(prefix)?;
    rest.split('`').next()
}

/// The dotted key of a deserialization error. serde_path_to_error gives the
/// path to the value being read; a missing field is reported at its parent,
/// and inside an internally tagged enum (buffered by serde) the path stops at
/// the enum, so the field named in the message is appended where needed.
fn path_error(root: &str, path: &str, message: &str) -> ConfigError {
    let message = strip_position(message);
    let mut key = root.to_string();
    if path != "." && !path.is_empty() {
        key.push('.');
        key.push_str(path);
    }
    let last = path.rsplit('.').next().unwrap_or("");
    if let Some(field) = quoted_field(&message, "unknown field `") {
        if last != field {
            key = format!("{key}.{field}");
        }
        return ConfigError { key, message: "unknown field".into() };
    }
    if let Some(field) = quoted_field(&message, "missing field `") {
        return ConfigError { key: format!("{key}.{field}"), message: "missing field".into() };
    }
    ConfigError { key, message }
}

/// JSON Schema of every root of the contract, keyed by type name.
pub fn schemas() -> serde_json::Value {
    serde_json::json!({
        "ThermalConfig": schemars::schema_for!(ThermalConfig),
        "CoupledConfig": schemars::schema_for!(CoupledConfig),
        "BrushParams": schemars::schema_for!(BrushParams),
        "MfParams": schemars::schema_for!(MfParams),
        "WheelsConfig": schemars::schema_for!(WheelsConfig),
        "BikeConfig": schemars::schema_for!(BikeConfig),
        "ExperimentConfig": schemars::schema_for!(crate::characterization::ExperimentConfig),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_keys_are_dotted_paths() {
        let e = path_error("config", "frictionn", "unknown field `frictionn`, expected one of `a`, `b` at line 1 column 9");
        assert_eq!((e.key.as_str(), e.message.as_str()), ("config.frictionn", "unknown field"));
        let e = path_error("config", ".", "missing field `friction` at line 1 column 40");
        assert_eq!(e.key, "config.friction");
        let e = path_error("config", "outside_convection", "unknown field `hh`, expected `h` at line 3 column 2");
        assert_eq!(e.key, "config.outside_convection.hh");
        let e = path_error("config", "dt", "invalid type: string \"x\", expected f64 at line 1 column 9");
        assert_eq!((e.key.as_str(), e.message.as_str()), ("config.dt", "invalid type: string \"x\", expected f64"));
    }

    /// A complete thermal config, as the Python package sends it.
    fn thermal() -> serde_json::Value {
        let material = serde_json::json!({
            "density": 1150.0,
            "specific_heat": {"temperature": [273.0, 423.0], "value": [1400.0, 1900.0]},
            "conductivity": {"temperature": [293.0], "value": [0.25]},
        });
        let layers: Vec<_> = crate::LAYER_NAMES
            .iter()
            .map(|n| serde_json::json!({"name": n, "thickness": 0.002, "nodes": 2, "material": material, "conductivity_ratio": [1.0, 1.0]}))
            .collect();
        serde_json::json!({
            "geometry": {"unloaded_radius": 0.3, "crown_radius": 0.09, "tread_width": 0.18},
            "layers": layers,
            "rib_widths": [0.09, 0.09],
            "lateral_cell_width": 0.09,
            "sectors": 1,
            "dt": 0.1,
            "patch": {"model": "toroidal", "kz0": 4e4, "kz_per_pa": 0.8},
            "friction": {"share_to_tire": 0.7},
            "strain_energy_loss": null,
            "road_conduction": {"law": "constant", "conductance": 5000.0},
            "outside_convection": {"law": "correlation", "scale": 1.0},
            "inside_convection": {"h0": 5.0, "h1": 2.0, "exponent": 0.8},
            "radiation": null,
            "inner_air": {"volume": 0.02, "set_pressure_abs": 2.9e5, "set_temperature": 293.15,
                          "ambient_pressure": 101325.0, "fixed_temperature": false},
            "initial_temperature": 293.15,
            "initial_air_temperature": 293.15,
            "initial_field": null,
            "wheel": null,
            "blanket": null,
            "infrared": null,
            "probe": null,
            "initial_wheel": null,
        })
    }

    fn thermal_error(v: &serde_json::Value) -> ConfigError {
        ThermalConfig::from_json(&v.to_string()).expect_err("must be refused")
    }

    #[test]
    fn a_complete_config_parses_and_null_switches_off() {
        let cfg = ThermalConfig::from_json(&thermal().to_string()).unwrap();
        assert!(cfg.friction.is_some() && cfg.strain_energy_loss.is_none());
        assert!(crate::ThermalModel::new(cfg, 0.0).is_ok());
    }

    #[test]
    fn a_misspelt_key_is_refused_by_name() {
        let mut v = thermal();
        let f = v.as_object_mut().unwrap().remove("friction").unwrap();
        v["frictionn"] = f.clone();
        let e = thermal_error(&v);
        assert_eq!((e.key.as_str(), e.message.as_str()), ("config.frictionn", "unknown field"), "{e}");
        // Nested, in a list, and inside a tagged section.
        let mut v = thermal();
        v["layers"][3]["material"]["densityy"] = 1.0.into();
        assert_eq!(thermal_error(&v).key, "config.layers[3].material.densityy");
        let mut v = thermal();
        v["outside_convection"]["h"] = 10.0.into();
        assert_eq!(thermal_error(&v).key, "config.outside_convection.h");
        let mut v = thermal();
        v["friction"]["share"] = 0.5.into();
        assert_eq!(thermal_error(&v).to_string(), "config.friction.share: unknown field");
    }

    #[test]
    fn a_missing_section_is_an_error_naming_it() {
        for section in ["friction", "strain_energy_loss", "road_conduction", "outside_convection", "inside_convection", "radiation"] {
            let mut v = thermal();
            v.as_object_mut().unwrap().remove(section);
            let e = thermal_error(&v);
            assert_eq!(e.key, format!("config.{section}"), "{e}");
            assert_eq!(e.message, "missing field", "{e}");
        }
        let mut v = thermal();
        v["inner_air"].as_object_mut().unwrap().remove("fixed_temperature");
        assert_eq!(thermal_error(&v).key, "config.inner_air.fixed_temperature");
        let mut v = thermal();
        v["patch"].as_object_mut().unwrap().remove("kz0");
        assert_eq!(thermal_error(&v).key, "config.patch.kz0");
    }

    #[test]
    fn wrong_types_and_trailing_text_are_named() {
        let mut v = thermal();
        v["dt"] = "0.1".into();
        let e = thermal_error(&v);
        assert_eq!(e.key, "config.dt");
        assert!(e.message.starts_with("invalid type"), "{e}");
        let e = ThermalConfig::from_json(&format!("{} x", thermal())).err().unwrap();
        assert_eq!(e.key, "config");
    }

    #[test]
    fn mechanics_errors_carry_the_whole_path() {
        let brush = serde_json::json!({
            "bristles": 20, "rows": 1,
            "longitudinal": {"k1": 3e7, "k2": 0.0, "eta": 0.0}, "lateral": {"k1": 3e7, "k2": 0.0, "eta": 0.0},
            "friction_x": {"mu_static": 1.2, "mu_coulomb": 1.2, "v_stribeck": 1.0},
            "friction_y": {"mu_static": 1.2, "mu_coulomb": 1.2, "v_stribeck": 1.0},
            "pressure_exponent": 2.0, "camber_spin_factor": 0.0, "vertical": null, "texture": null,
        });
        assert!(BrushParams::from_json(&brush.to_string()).is_ok());
        let mut b = brush.clone();
        b.as_object_mut().unwrap().remove("texture");
        assert_eq!(BrushParams::from_json(&b.to_string()).err().unwrap().key, "brush.texture");
        let coupled = |mechanics: serde_json::Value| {
            serde_json::json!({"mechanics": mechanics, "grip": null, "grip_layer": "tread_core", "coupled": true,
                               "mechanics_dt": 1e-3, "relaxation_fraction": 0.5}).to_string()
        };
        let ok = coupled(serde_json::json!({"brush": {"params": brush, "magic_formula": null}}));
        assert!(CoupledConfig::from_json(&ok).is_ok());
        let mut b = brush.clone();
        b["lateral"]["k3"] = 1.0.into();
        let e = CoupledConfig::from_json(&coupled(serde_json::json!({"brush": {"params": b, "magic_formula": null}}))).err().unwrap();
        assert_eq!(e.key, "coupled.mechanics.brush.params.lateral.k3");
        let e = CoupledConfig::from_json(&coupled(serde_json::json!({"brush": {"params": brush}}))).err().unwrap();
        assert_eq!(e.key, "coupled.mechanics.brush.magic_formula");
        let mf = serde_json::json!({"mf": {"params": {"FNOMIN": 1000.0, "PKY11": 1.0}, "limits": true, "alpha_star": true, "transient": true}});
        let e = CoupledConfig::from_json(&coupled(mf)).err().unwrap();
        assert_eq!(e.to_string(), "coupled.mechanics.mf.params.PKY11: unknown field");
        let mf = serde_json::json!({"mf": {"params": {"FNOMIN": 1000.0}, "limits": true, "alpha_star": true}});
        let e = CoupledConfig::from_json(&coupled(mf)).err().unwrap();
        assert_eq!(e.key, "coupled.mechanics.mf.transient");
        // The Magic Formula coefficients alone: missing ones default (as in a .tir file), unknown ones are named.
        assert!(MfParams::from_json(r#"{"FNOMIN": 1000.0}"#).is_ok());
        assert_eq!(MfParams::from_json(r#"{"FNOMINN": 1000.0}"#).err().unwrap().key, "params.FNOMINN");
    }

    #[test]
    fn every_root_has_a_schema_without_unknown_fields() {
        let s = schemas();
        for name in ["ThermalConfig", "CoupledConfig", "BrushParams", "MfParams"] {
            assert_eq!(s[name]["additionalProperties"], serde_json::Value::Bool(false), "{name}");
        }
        let required = s["ThermalConfig"]["required"].as_array().unwrap();
        for section in ["friction", "strain_energy_loss", "road_conduction", "outside_convection", "inside_convection", "radiation"] {
            assert!(required.iter().any(|r| r == section), "{section} must be required");
        }
    }
}
