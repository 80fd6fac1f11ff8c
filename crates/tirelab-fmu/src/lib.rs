//! The coupled tire of tirelab-core as an FMI 3.0 co-simulation FMU: a
//! native library exporting the 75 functions of `fmi3Functions.h`, no
//! Python inside. `tirelab fmu export` writes the model description and the
//! tire's configs (`resources/thermal.json`, `resources/coupled.json`) and
//! zips them with this library as `binaries/x86_64-linux/tirelab_tire.so`.
//!
//! Co-simulation only, without event mode, early return or intermediate
//! updates: each `fmi3DoStep` holds the inputs set and steps the tire
//! component by the communication step (mechanics at their rate inside, the
//! thermal model at its own). The other interfaces' functions log why they
//! are not supported and return `fmi3Error`, as the standard asks. No panic
//! crosses into the importer: one is reported as `fmi3Fatal`.

pub mod model;

use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub use model::token;
use model::Fmu;

/// fmi3Status.
pub type Status = i32;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

type LogMessage = Option<unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char)>;

/// What an instance pointer points to.
pub struct Instance {
    fmu: Fmu,
    name: String,
    env: *mut c_void,
    log: LogMessage,
    /// After a panic (fmi3Fatal) only fmi3FreeInstance is allowed.
    fatal: bool,
}

impl Instance {
    fn say(&self, status: Status, message: &str) {
        say(self.log, self.env, &self.name, status, message);
    }
}

fn say(log: LogMessage, env: *mut c_void, name: &str, status: Status, message: &str) {
    if let Some(log) = log {
        let category = match status {
            FATAL => c"logStatusFatal",
            ERROR => c"logStatusError",
            _ => c"logStatusWarning",
        };
        let text = CString::new(format!("{name}: {message}").replace('\0', " ")).unwrap();
        // SAFETY: the importer's callback, given its own environment and NUL-terminated strings
        unsafe { log(env, status, category.as_ptr(), text.as_ptr()) };
    }
}

/// Runs `f` on the instance; an error is logged as `fmi3Error`, a panic as
/// `fmi3Fatal`, after which the instance refuses all but being freed.
///
/// # Safety
/// `instance` null, or one `fmi3InstantiateCoSimulation` returned and not yet freed.
unsafe fn with(instance: *mut c_void, what: &str, f: impl FnOnce(&mut Instance) -> Result<(), String>) -> Status {
    if instance.is_null() {
        return ERROR;
    }
    // SAFETY: the caller's promise
    let inst = unsafe { &mut *(instance as *mut Instance) };
    if inst.fatal {
        inst.say(FATAL, &format!("{what}: the instance had a fatal error: free it"));
        return FATAL;
    }
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(Ok(())) => OK,
        Ok(Err(message)) => {
            inst.say(ERROR, &format!("{what}: {message}"));
            ERROR
        }
        Err(_) => {
            inst.fatal = true;
            inst.say(FATAL, &format!("{what}: internal error in the core, please report it"));
            FATAL
        }
    }
}

unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the caller passes a NUL-terminated string
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: the caller passes n elements
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(instance: *mut c_void, _on: bool, _n: usize, _categories: *const *const c_char) -> Status {
    unsafe { with(instance, "fmi3SetDebugLogging", |_| Ok(())) }
}

/// # Safety
/// Strings NUL-terminated or null; `log` a valid callback or null.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    token_given: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required: *const u32,
    _n_required: usize,
    env: *mut c_void,
    log: LogMessage,
    _intermediate: *const c_void,
) -> *mut c_void {
    let name = unsafe { text(instance_name) };
    let dir = unsafe { text(resource_path) };
    let given = unsafe { text(token_given) };
    let made = catch_unwind(|| {
        if event_mode_used {
            return Err("event mode is not supported (the tire has no events)".to_string());
        }
        if dir.is_empty() {
            return Err("no resource path: the tire's configs are in the FMU's resources".to_string());
        }
        let fmu = Fmu::from_resources(&PathBuf::from(&dir))?;
        if given != fmu.token() {
            return Err(format!("instantiation token {given} is not this FMU's {}: the model description and the resources do not belong together", fmu.token()));
        }
        Ok(fmu)
    });
    match made {
        Ok(Ok(fmu)) => Box::into_raw(Box::new(Instance { fmu, name, env, log, fatal: false })) as *mut c_void,
        Ok(Err(message)) => {
            say(log, env, &name, ERROR, &format!("fmi3InstantiateCoSimulation: {message}"));
            std::ptr::null_mut()
        }
        Err(_) => {
            say(log, env, &name, FATAL, "fmi3InstantiateCoSimulation: internal error in the core, please report it");
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// Strings NUL-terminated or null; `log` a valid callback or null.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    name: *const c_char, _t: *const c_char, _r: *const c_char, _v: bool, _l: bool, env: *mut c_void, log: LogMessage,
) -> *mut c_void {
    say(log, env, &unsafe { text(name) }, ERROR, "model exchange is not supported: this FMU is co-simulation only");
    std::ptr::null_mut()
}

/// # Safety
/// Strings NUL-terminated or null; `log` a valid callback or null.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    name: *const c_char, _t: *const c_char, _r: *const c_char, _v: bool, _l: bool, env: *mut c_void, log: LogMessage,
    _clock: *const c_void, _lock: *const c_void, _unlock: *const c_void,
) -> *mut c_void {
    say(log, env, &unsafe { text(name) }, ERROR, "scheduled execution is not supported: this FMU is co-simulation only");
    std::ptr::null_mut()
}

/// # Safety
/// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    if !instance.is_null() {
        // SAFETY: an instance from fmi3InstantiateCoSimulation, freed once
        drop(unsafe { Box::from_raw(instance as *mut Instance) });
    }
}

/// # Safety
/// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void, _tolerance_defined: bool, _tolerance: f64, start_time: f64, _stop_defined: bool, _stop: f64,
) -> Status {
    unsafe { with(instance, "fmi3EnterInitializationMode", |i| i.fmu.enter_initialization(start_time)) }
}

/// # Safety
/// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> Status {
    unsafe { with(instance, "fmi3ExitInitializationMode", |i| i.fmu.exit_initialization()) }
}

/// # Safety
/// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: *mut c_void) -> Status {
    // without event mode the FMU is in step mode after initialization: entering it again is a no-op
    unsafe {
        with(instance, "fmi3EnterStepMode", |i| match i.fmu.mode() {
            model::Mode::Step => Ok(()),
            mode => Err(format!("in mode {mode:?}")),
        })
    }
}

/// # Safety
/// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> Status {
    unsafe {
        with(instance, "fmi3Terminate", |i| {
            i.fmu.terminate();
            Ok(())
        })
    }
}

/// # Safety
/// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> Status {
    unsafe { with(instance, "fmi3Reset", |i| i.fmu.reset()) }
}

/// # Safety
/// `vr` holds `nvr` value references, `values` room for `n_values` numbers.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(instance: *mut c_void, vr: *const u32, nvr: usize, values: *mut f64, n_values: usize) -> Status {
    let refs = unsafe { slice(vr, nvr) };
    let fill = |i: &mut Instance| {
        if n_values != refs.len() {
            return Err(format!("{} value references, room for {n_values} values", refs.len()));
        }
        for (k, &r) in refs.iter().enumerate() {
            let v = i.fmu.get(r)?;
            // SAFETY: values has n_values = nvr elements
            unsafe { *values.add(k) = v };
        }
        Ok(())
    };
    unsafe { with(instance, "fmi3GetFloat64", fill) }
}

/// # Safety
/// `vr` holds `nvr` value references, `values` `n_values` numbers.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(instance: *mut c_void, vr: *const u32, nvr: usize, values: *const f64, n_values: usize) -> Status {
    let (refs, vals) = unsafe { (slice(vr, nvr), slice(values, n_values)) };
    unsafe {
        with(instance, "fmi3SetFloat64", |i| {
            if vals.len() != refs.len() {
                return Err(format!("{} value references, {} values", refs.len(), vals.len()));
            }
            refs.iter().zip(vals).try_for_each(|(&r, &v)| i.fmu.set(r, v))
        })
    }
}

/// # Safety
/// Out-pointers null or valid for one write each.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void, t: f64, h: f64, _no_set_state_prior: bool, event_handling_needed: *mut bool,
    terminate: *mut bool, early_return: *mut bool, last_successful_time: *mut f64,
) -> Status {
    for flag in [event_handling_needed, terminate, early_return] {
        if !flag.is_null() {
            // SAFETY: the importer's out-parameter
            unsafe { *flag = false };
        }
    }
    let status = unsafe { with(instance, "fmi3DoStep", |i| i.fmu.do_step(t, h)) };
    if !last_successful_time.is_null() && !instance.is_null() {
        // SAFETY: as above; the instance is live
        let now = unsafe { &mut *(instance as *mut Instance) }.fmu.get(model::VR_TIME).unwrap_or(t);
        unsafe { *last_successful_time = now };
    }
    status
}

/// The variables and the instantiation token of a tire's FMU, as JSON
/// (`{"variables": [...], "token": "{...}"}`), for the export to write the
/// model description from; null (and the reason in `error`, which the
/// caller frees with `tirelab_fmu_free`) if the configs do not build a tire.
///
/// # Safety
/// Both configs NUL-terminated JSON; `error` null or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn tirelab_fmu_describe(thermal: *const c_char, coupled: *const c_char, error: *mut *mut c_char) -> *mut c_char {
    let (thermal, coupled) = unsafe { (text(thermal), text(coupled)) };
    let result = catch_unwind(|| {
        let fmu = Fmu::new(&thermal, &coupled)?;
        Ok::<_, String>(serde_json::json!({"variables": fmu.variables(), "token": fmu.token()}).to_string())
    })
    .unwrap_or_else(|_| Err("internal error in the core, please report it".to_string()));
    match result {
        Ok(json) => CString::new(json).unwrap().into_raw(),
        Err(message) => {
            if !error.is_null() {
                // SAFETY: the caller's out-parameter
                unsafe { *error = CString::new(message.replace('\0', " ")).unwrap().into_raw() };
            }
            std::ptr::null_mut()
        }
    }
}

/// Frees a string `tirelab_fmu_describe` returned.
///
/// # Safety
/// `p` from `tirelab_fmu_describe`, freed once, or null.
#[no_mangle]
pub unsafe extern "C" fn tirelab_fmu_free(p: *mut c_char) {
    if !p.is_null() {
        drop(unsafe { CString::from_raw(p) });
    }
}

/// The functions of fmi3Functions.h this FMU does not support: each logs
/// why and returns fmi3Error. Only the instance, their first argument, is
/// declared: under the C calling conventions of the platform the FMU is
/// built for (x86_64 System V) the caller passes and clears the others, and
/// they are never read.
macro_rules! unsupported {
    ($($name:ident: $why:literal),* $(,)?) => {$(
        /// # Safety
        /// `instance` from fmi3InstantiateCoSimulation, not yet freed (or null).
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: *mut c_void) -> Status {
            unsafe { with(instance, stringify!($name), |_| Err($why.to_string())) }
        }
    )*};
}

unsupported! {
    fmi3EnterEventMode: "event mode is not supported (the tire has no events)",
    fmi3GetFloat32: "no Float32 variables", fmi3GetInt8: "no Int8 variables", fmi3GetUInt8: "no UInt8 variables",
    fmi3GetInt16: "no Int16 variables", fmi3GetUInt16: "no UInt16 variables", fmi3GetInt32: "no Int32 variables",
    fmi3GetUInt32: "no UInt32 variables", fmi3GetInt64: "no Int64 variables", fmi3GetUInt64: "no UInt64 variables",
    fmi3GetBoolean: "no Boolean variables", fmi3GetString: "no String variables", fmi3GetBinary: "no Binary variables",
    fmi3GetClock: "no clocks",
    fmi3SetFloat32: "no Float32 variables", fmi3SetInt8: "no Int8 variables", fmi3SetUInt8: "no UInt8 variables",
    fmi3SetInt16: "no Int16 variables", fmi3SetUInt16: "no UInt16 variables", fmi3SetInt32: "no Int32 variables",
    fmi3SetUInt32: "no UInt32 variables", fmi3SetInt64: "no Int64 variables", fmi3SetUInt64: "no UInt64 variables",
    fmi3SetBoolean: "no Boolean variables", fmi3SetString: "no String variables", fmi3SetBinary: "no Binary variables",
    fmi3SetClock: "no clocks",
    fmi3GetNumberOfVariableDependencies: "variable dependencies are not provided",
    fmi3GetVariableDependencies: "variable dependencies are not provided",
    fmi3GetFMUState: "the FMU state cannot be got or set", fmi3SetFMUState: "the FMU state cannot be got or set",
    fmi3FreeFMUState: "the FMU state cannot be got or set",
    fmi3SerializedFMUStateSize: "the FMU state cannot be serialized", fmi3SerializeFMUState: "the FMU state cannot be serialized",
    fmi3DeserializeFMUState: "the FMU state cannot be serialized",
    fmi3GetDirectionalDerivative: "directional derivatives are not provided",
    fmi3GetAdjointDerivative: "adjoint derivatives are not provided",
    fmi3EnterConfigurationMode: "no structural parameters", fmi3ExitConfigurationMode: "no structural parameters",
    fmi3GetIntervalDecimal: "no clocks", fmi3GetIntervalFraction: "no clocks", fmi3GetShiftDecimal: "no clocks",
    fmi3GetShiftFraction: "no clocks", fmi3SetIntervalDecimal: "no clocks", fmi3SetIntervalFraction: "no clocks",
    fmi3SetShiftDecimal: "no clocks", fmi3SetShiftFraction: "no clocks",
    fmi3EvaluateDiscreteStates: "event mode is not supported", fmi3UpdateDiscreteStates: "event mode is not supported",
    fmi3EnterContinuousTimeMode: "model exchange is not supported", fmi3CompletedIntegratorStep: "model exchange is not supported",
    fmi3SetTime: "model exchange is not supported", fmi3SetContinuousStates: "model exchange is not supported",
    fmi3GetContinuousStateDerivatives: "model exchange is not supported", fmi3GetEventIndicators: "model exchange is not supported",
    fmi3GetContinuousStates: "model exchange is not supported", fmi3GetNominalsOfContinuousStates: "model exchange is not supported",
    fmi3GetNumberOfEventIndicators: "model exchange is not supported",
    fmi3GetNumberOfContinuousStates: "model exchange is not supported",
    fmi3GetOutputDerivatives: "output derivatives are not provided",
    fmi3ActivateModelPartition: "scheduled execution is not supported",
}

#[cfg(test)]
mod tests;
