//! The FMU through its C functions, against the tire component it wraps.
//! The configs are those `tirelab fmu export` writes for the shipped
//! rear_180_55_ZR17 (tests/data, written by the Python package's
//! `tirelab.coupled._component_configs`).

use super::model::{VR_INPUTS, VR_OUTPUTS, VR_PARAMETERS, VR_TIME};
use super::*;
use std::sync::Mutex;
use tirelab_core::thermal::{ThermalConfig, ThermalModel};
use tirelab_core::tire::{CoupledConfig, TireComponent, TireOutput, WheelState};

const THERMAL: &str = include_str!("../tests/data/thermal.json");
const COUPLED: &str = include_str!("../tests/data/coupled.json");

static LOG: Mutex<Vec<(Status, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn logger(_env: *mut c_void, status: Status, _category: *const c_char, message: *const c_char) {
    LOG.lock().unwrap().push((status, unsafe { text(message) }));
}

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn instantiate_with(dir: &str, token_given: &str) -> *mut c_void {
    let name = CString::new("tire").unwrap();
    let dir = CString::new(dir).unwrap();
    let token_given = CString::new(token_given).unwrap();
    unsafe {
        fmi3InstantiateCoSimulation(name.as_ptr(), token_given.as_ptr(), dir.as_ptr(), false, false, false, false,
                                    std::ptr::null(), 0, std::ptr::null_mut(), Some(logger), std::ptr::null())
    }
}

fn instantiate(dir: &str) -> *mut c_void {
    instantiate_with(dir, &token(THERMAL, COUPLED))
}

fn get(i: *mut c_void, vr: u32) -> f64 {
    let mut v = f64::NAN;
    assert_eq!(unsafe { fmi3GetFloat64(i, &vr, 1, &mut v, 1) }, OK);
    v
}

fn set(i: *mut c_void, vr: u32, v: f64) -> Status {
    unsafe { fmi3SetFloat64(i, &vr, 1, &v, 1) }
}

fn wheel(t: f64) -> WheelState {
    WheelState { fz: 1200.0 + 300.0 * t.sin(), vx: 30.0, slip_ratio: 0.02, slip_angle: 0.01 * (2.0 * t).cos(),
                 camber: 0.6 * (0.5 * t).sin(), t_air: 298.0, t_track: 315.0 }
}

fn step(i: *mut c_void, t: f64, h: f64) -> Status {
    let (mut a, mut b, mut c, mut last) = (true, true, true, f64::NAN);
    let s = unsafe { fmi3DoStep(i, t, h, true, &mut a, &mut b, &mut c, &mut last) };
    assert!(!a && !b && !c);
    s
}

/// Stepped through fmi3SetFloat64 / fmi3DoStep / fmi3GetFloat64, the FMU
/// gives what the tire component gives on the same steps, every output by
/// its value reference, and its parameters reach the tire.
#[test]
fn the_fmu_steps_the_tire_component_and_names_its_variables() {
    let i = instantiate(&format!("{}/", resources().display()));
    assert!(!i.is_null());
    assert_eq!(set(i, VR_PARAMETERS + 2, 1.7e5), OK); // inflation_pressure, gauge
    assert_eq!(set(i, VR_PARAMETERS, 330.0), OK); // initial_temperature
    assert_eq!(unsafe { fmi3EnterInitializationMode(i, false, 0.0, 2.0, false, 0.0) }, OK);
    assert_eq!(unsafe { fmi3ExitInitializationMode(i) }, OK);
    let mut thermal: serde_json::Value = serde_json::from_str(THERMAL).unwrap();
    thermal["initial_temperature"] = serde_json::json!(330.0);
    thermal["inner_air"]["set_pressure_abs"] = serde_json::json!(1.7e5 + 101325.0);
    let model = ThermalModel::new(ThermalConfig::from_json(&thermal.to_string()).unwrap(), 2.0).unwrap();
    let mut tire = TireComponent::new(model, CoupledConfig::from_json(COUPLED).unwrap()).unwrap();
    let names = TireOutput::NAMES;
    let at = |name: &str| VR_OUTPUTS + names.iter().position(|n| *n == name).unwrap() as u32;
    assert!((get(i, at("T_tread_core")) - 330.0).abs() < 1e-9);
    assert_eq!(get(i, VR_TIME), 2.0);
    let h = 1e-3;
    for k in 0..1500 {
        let t = 2.0 + k as f64 * h;
        let w = wheel(t);
        for (j, v) in w.as_array().into_iter().enumerate() {
            assert_eq!(set(i, VR_INPUTS + j as u32, v), OK);
        }
        assert_eq!(step(i, t, h), OK);
        let want = tire.step(&w, h).unwrap().as_array();
        if k % 100 == 99 {
            for (j, want) in want.iter().enumerate() {
                assert_eq!(get(i, VR_OUTPUTS + j as u32).to_bits(), want.to_bits(), "{} at step {k}", names[j]);
            }
        }
    }
    assert!((get(i, VR_TIME) - 3.5).abs() < 1e-12);
    assert!(get(i, at("Fy")).abs() > 100.0 && get(i, at("T_tread_surface")) != 330.0);
    unsafe { fmi3FreeInstance(i) };
}

/// What FMI forbids or the tire cannot take is fmi3Error with a message,
/// and the instance goes on.
#[test]
fn bad_calls_are_errors_that_say_why() {
    let i = instantiate(&resources().display().to_string());
    assert!(!i.is_null());
    let said = |needle: &str| LOG.lock().unwrap().iter().any(|(s, m)| *s == ERROR && m.contains(needle));
    assert_eq!(set(i, VR_PARAMETERS + 3, -1.0), ERROR);
    assert!(said("parameter mechanics_dt: -1 must be a positive number"));
    assert_eq!(set(i, VR_OUTPUTS, 1.0), ERROR);
    assert!(said("value reference 100 is not an input or a parameter"));
    assert_eq!(step(i, 0.0, 1e-3), ERROR);
    assert!(said("fmi3DoStep in mode Instantiated"));
    assert_eq!(unsafe { fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0) }, OK);
    assert_eq!(unsafe { fmi3ExitInitializationMode(i) }, OK);
    assert_eq!(set(i, VR_PARAMETERS + 3, 2e-3), ERROR);
    assert!(said("parameter mechanics_dt is fixed"));
    assert_eq!(set(i, VR_PARAMETERS + 4, 0.8), OK); // road_grip is tunable
    assert_eq!(step(i, 0.5, 1e-3), ERROR);
    assert!(said("communication point 0.5 s is not the FMU's time 0 s"));
    assert_eq!(set(i, VR_INPUTS, f64::NAN), ERROR);
    assert!(said("input Fz: NaN is not a finite number"));
    assert_eq!(step(i, 0.0, 1e-3), OK); // Fz 0: the wheel in the air, a normal case
    assert_eq!(unsafe { fmi3EnterEventMode(i) }, ERROR);
    assert!(said("fmi3EnterEventMode: event mode is not supported"));
    assert_eq!(unsafe { fmi3Reset(i) }, OK);
    assert_eq!(get(i, VR_PARAMETERS + 4), 1.0);
    unsafe { fmi3FreeInstance(i) };
    assert!(instantiate("/nonexistent/").is_null());
    assert!(said("fmi3InstantiateCoSimulation: /nonexistent/thermal.json"));
    assert!(instantiate_with(&resources().display().to_string(), "{00000000-0000-0000-0000-000000000000}").is_null());
    assert!(said("is not this FMU's"));
}

/// A config the core refuses is named in the description's error.
#[test]
fn describe_lists_the_variables_or_says_what_is_wrong() {
    let (t, c) = (CString::new(THERMAL).unwrap(), CString::new(COUPLED).unwrap());
    let json = unsafe { tirelab_fmu_describe(t.as_ptr(), c.as_ptr(), std::ptr::null_mut()) };
    assert!(!json.is_null());
    let d: serde_json::Value = serde_json::from_str(&unsafe { text(json) }).unwrap();
    unsafe { tirelab_fmu_free(json) };
    let vars = d["variables"].as_array().unwrap();
    // the tire has no needle probe: its three outputs (NaN) are not variables
    assert_eq!(vars.len(), 1 + WheelState::NAMES.len() + TireOutput::NAMES.len() - 3 + model::PARAMETERS.len());
    assert_eq!(vars[1]["name"], "Fz");
    assert!(vars.iter().all(|v| !v["name"].as_str().unwrap().starts_with("T_probe")));
    assert!(vars.iter().any(|v| v["name"] == "T_ir_centre"));
    assert_eq!(d["token"], token(THERMAL, COUPLED));
    let bad = CString::new(THERMAL.replacen("\"dt\"", "\"dtt\"", 1)).unwrap();
    let mut error = std::ptr::null_mut();
    assert!(unsafe { tirelab_fmu_describe(bad.as_ptr(), c.as_ptr(), &mut error) }.is_null());
    let message = unsafe { text(error) };
    unsafe { tirelab_fmu_free(error) };
    assert!(message.contains("dtt"), "{message}");
}
