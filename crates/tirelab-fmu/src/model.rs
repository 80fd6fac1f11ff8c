//! The FMU's model in safe Rust: one coupled tire (`TireComponent`) built
//! from the configs the export wrote into the FMU's resources, its
//! variables by value reference, and the states FMI 3.0 steps it through.

use std::path::Path;

use serde_json::{json, Value};
use tirelab_core::thermal::{ThermalConfig, ThermalModel};
use tirelab_core::tire::{CoupledConfig, TireComponent, TireOutput, WheelState};

/// Value references: the time, then the wheel's inputs, the tire's outputs
/// and the parameters, each block in the order of its names.
pub const VR_TIME: u32 = 0;
pub const VR_INPUTS: u32 = 1;
pub const VR_OUTPUTS: u32 = 100;
pub const VR_PARAMETERS: u32 = 1000;

const N_INPUTS: usize = WheelState::NAMES.len();
const N_OUTPUTS: usize = TireOutput::NAMES.len();

/// The parameters: name, unit, variability, description. Their start values
/// are the tire's, read from the resources.
pub const PARAMETERS: [(&str, &str, &str, &str); 5] = [
    ("initial_temperature", "K", "fixed", "temperature of the tire and wheel at the start"),
    ("initial_air_temperature", "K", "fixed", "inner-air temperature at the start"),
    ("inflation_pressure", "Pa", "fixed", "gauge inflation pressure, set at the tire's set temperature"),
    ("mechanics_dt", "s", "fixed", "longest mechanics substep"),
    ("road_grip", "1", "tunable", "factor on the tire's friction (1: the road its data are for)"),
];
const N_PARAMETERS: usize = PARAMETERS.len();
/// The wheel's inputs before any is set: standing, unloaded, in still air at 20 degC.
pub const INPUT_STARTS: [f64; N_INPUTS] = [0.0, 0.0, 0.0, 0.0, 0.0, 293.15, 293.15];

/// The instantiation token: the configs' 128-bit FNV-1a hash as a GUID, so
/// that a model description and the resources it was written with belong together.
pub fn token(thermal: &str, coupled: &str) -> String {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in thermal.bytes().chain([0u8]).chain(coupled.bytes()) {
        h ^= b as u128;
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    let x = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &x[0..8], &x[8..12], &x[12..16], &x[16..20], &x[20..32])
}

/// Where the instance is in FMI's state machine (co-simulation, no event mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    Initialization,
    Step,
    Terminated,
}

pub struct Fmu {
    /// The instantiation token of these configs (`token`).
    token: String,
    thermal: Value,
    coupled: Value,
    defaults: [f64; N_PARAMETERS],
    params: [f64; N_PARAMETERS],
    inputs: [f64; N_INPUTS],
    outputs: [f64; N_OUTPUTS],
    tire: Option<TireComponent>,
    start_time: f64,
    mode: Mode,
}

fn number(v: &Value, path: &[&str]) -> Result<f64, String> {
    path.iter()
        .try_fold(v, |v, k| v.get(k))
        .and_then(Value::as_f64)
        .ok_or_else(|| format!("the tire's config has no number at {}", path.join(".")))
}

impl Fmu {
    /// From the thermal and coupled configs as JSON (the core's contract).
    pub fn new(thermal_json: &str, coupled_json: &str) -> Result<Self, String> {
        let thermal: Value = serde_json::from_str(thermal_json).map_err(|e| format!("thermal.json: {e}"))?;
        let coupled: Value = serde_json::from_str(coupled_json).map_err(|e| format!("coupled.json: {e}"))?;
        let gauge = number(&thermal, &["inner_air", "set_pressure_abs"])? - number(&thermal, &["inner_air", "ambient_pressure"])?;
        let defaults = [
            number(&thermal, &["initial_temperature"])?,
            number(&thermal, &["initial_air_temperature"])?,
            gauge,
            number(&coupled, &["mechanics_dt"])?,
            1.0,
        ];
        let mut fmu = Self {
            token: token(thermal_json, coupled_json),
            thermal,
            coupled,
            defaults,
            params: defaults,
            inputs: INPUT_STARTS,
            outputs: [0.0; N_OUTPUTS],
            tire: None,
            start_time: 0.0,
            mode: Mode::Instantiated,
        };
        fmu.build()?; // the configs are checked here, at instantiation, not at the first step
        Ok(fmu)
    }

    /// From `thermal.json` and `coupled.json` in the FMU's resources folder.
    pub fn from_resources(dir: &Path) -> Result<Self, String> {
        let read = |name: &str| {
            std::fs::read_to_string(dir.join(name)).map_err(|e| format!("{}: {e}", dir.join(name).display()))
        };
        Self::new(&read("thermal.json")?, &read("coupled.json")?)
    }

    pub fn token(&self) -> &str {
        &self.token
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The variables as the model description lists them (JSON): name,
    /// value reference, causality, variability and start where FMI asks one.
    pub fn variables(&self) -> Value {
        let mut vars = vec![json!({"name": "time", "vr": VR_TIME, "causality": "independent", "variability": "continuous"})];
        for (i, name) in WheelState::NAMES.iter().enumerate() {
            vars.push(json!({"name": name, "vr": VR_INPUTS + i as u32, "causality": "input",
                             "variability": "continuous", "start": INPUT_STARTS[i]}));
        }
        // outputs this tire does not have (a sensor it is not fitted with) are NaN: not variables
        for (i, name) in TireOutput::NAMES.iter().enumerate().filter(|(i, _)| self.outputs[*i].is_finite()) {
            vars.push(json!({"name": name, "vr": VR_OUTPUTS + i as u32, "causality": "output", "variability": "continuous"}));
        }
        for (i, (name, unit, variability, description)) in PARAMETERS.iter().enumerate() {
            vars.push(json!({"name": name, "vr": VR_PARAMETERS + i as u32, "causality": "parameter",
                             "variability": variability, "unit": unit, "description": description,
                             "start": self.defaults[i]}));
        }
        Value::Array(vars)
    }

    /// The configs with the parameters written in, and the tire built from
    /// them at the start time.
    fn build(&mut self) -> Result<(), String> {
        let [t0, t_air0, gauge, mechanics_dt, grip] = self.params;
        let mut thermal = self.thermal.clone();
        thermal["initial_temperature"] = json!(t0);
        thermal["initial_air_temperature"] = json!(t_air0);
        let ambient = number(&thermal, &["inner_air", "ambient_pressure"])?;
        thermal["inner_air"]["set_pressure_abs"] = json!(gauge + ambient);
        let mut coupled = self.coupled.clone();
        coupled["mechanics_dt"] = json!(mechanics_dt);
        let cfg = ThermalConfig::from_json(&thermal.to_string()).map_err(|e| e.to_string())?;
        let ccfg = CoupledConfig::from_json(&coupled.to_string()).map_err(|e| e.to_string())?;
        let model = ThermalModel::new(cfg, self.start_time).map_err(|e| e.to_string())?;
        let mut tire = TireComponent::new(model, ccfg).map_err(|e| e.to_string())?;
        tire.set_road_grip(grip).map_err(|e| format!("road_grip: {e}"))?;
        self.outputs = tire.output().as_array();
        self.tire = Some(tire);
        Ok(())
    }

    fn parameter(vr: u32) -> Option<usize> {
        vr.checked_sub(VR_PARAMETERS).map(|i| i as usize).filter(|&i| i < N_PARAMETERS)
    }

    fn input(vr: u32) -> Option<usize> {
        vr.checked_sub(VR_INPUTS).map(|i| i as usize).filter(|&i| i < N_INPUTS)
    }

    pub fn get(&mut self, vr: u32) -> Result<f64, String> {
        if vr == VR_TIME {
            return Ok(self.tire.as_ref().map_or(self.start_time, TireComponent::time));
        }
        if let Some(i) = Self::input(vr) {
            return Ok(self.inputs[i]);
        }
        if let Some(i) = Self::parameter(vr) {
            return Ok(self.params[i]);
        }
        match vr.checked_sub(VR_OUTPUTS).map(|i| i as usize).filter(|&i| i < N_OUTPUTS) {
            Some(i) => {
                if self.tire.is_none() {
                    self.build()?;
                }
                Ok(self.outputs[i])
            }
            None => Err(format!("no Float64 variable has value reference {vr}")),
        }
    }

    pub fn set(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if let Some(i) = Self::input(vr) {
            if !value.is_finite() {
                return Err(format!("input {}: {value} is not a finite number", WheelState::NAMES[i]));
            }
            self.inputs[i] = value;
            return Ok(());
        }
        let Some(i) = Self::parameter(vr) else {
            return Err(format!("value reference {vr} is not an input or a parameter: it cannot be set"));
        };
        let (name, _, variability, _) = PARAMETERS[i];
        if !(value.is_finite() && value > 0.0) {
            return Err(format!("parameter {name}: {value} must be a positive number"));
        }
        match (self.mode, variability) {
            (Mode::Instantiated | Mode::Initialization, _) => {
                self.params[i] = value;
                self.tire = None; // rebuilt with it
                Ok(())
            }
            (Mode::Step, "tunable") => {
                self.params[i] = value;
                let tire = self.tire.as_mut().expect("a stepping FMU has its tire");
                tire.set_road_grip(value).map_err(|e| format!("road_grip: {e}"))
            }
            _ => Err(format!("parameter {name} is fixed: it can only be set before initialization ends")),
        }
    }

    pub fn enter_initialization(&mut self, start_time: f64) -> Result<(), String> {
        if self.mode != Mode::Instantiated {
            return Err(format!("fmi3EnterInitializationMode in mode {:?}", self.mode));
        }
        if !start_time.is_finite() {
            return Err(format!("start time {start_time} is not a finite number"));
        }
        self.start_time = start_time;
        self.tire = None;
        self.mode = Mode::Initialization;
        Ok(())
    }

    pub fn exit_initialization(&mut self) -> Result<(), String> {
        if self.mode != Mode::Initialization {
            return Err(format!("fmi3ExitInitializationMode in mode {:?}", self.mode));
        }
        if self.tire.is_none() {
            self.build()?;
        }
        self.mode = Mode::Step;
        Ok(())
    }

    /// Advances the tire by `h` from the communication point `t` at the inputs set.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        if self.mode != Mode::Step {
            return Err(format!("fmi3DoStep in mode {:?}", self.mode));
        }
        let tire = self.tire.as_mut().expect("a stepping FMU has its tire");
        let now = tire.time();
        if (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(format!("communication point {t} s is not the FMU's time {now} s"));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communication step {h} s must be positive"));
        }
        let w = WheelState::from_array(self.inputs);
        let out = tire.step(&w, h).map_err(|e| e.to_string())?;
        self.outputs = out.as_array();
        Ok(())
    }

    pub fn terminate(&mut self) {
        self.mode = Mode::Terminated;
    }

    /// Back to the instantiated state with the tire's parameters and the inputs' starts.
    pub fn reset(&mut self) -> Result<(), String> {
        self.params = self.defaults;
        self.inputs = INPUT_STARTS;
        self.start_time = 0.0;
        self.mode = Mode::Instantiated;
        self.build()
    }
}
