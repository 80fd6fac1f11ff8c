//! Thin PyO3 bindings: numpy arrays in, numpy arrays out, whole time series
//! per call. No physics here.
//!
//! The contract is by name: configurations are JSON whose structure is
//! exported as JSON Schema (`config_schema`), inputs are mappings of channel
//! name to array (`INPUT_CHANNELS`, `MF_INPUTS`, ...), and outputs come back
//! as mappings of output name to array (`ENERGY_TERMS`, `TIRE_OUTPUTS`,
//! ...). The stub `python/tirelab/_core.pyi` types all of it.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use tirelab_core::tire::{CoupledConfig, CoupledModel};
use tirelab_core::mechanics::brush::{BrushInput, BrushModel, BrushOutput, BrushParams};
use tirelab_core::mechanics::mf::{self, MfInput, MfOutput, MfParams, Mode};
use tirelab_core::thermal::Energy;
use tirelab_core::tire::{Contact, Mechanics, Rates, TireComponent, TireOutput, TirePair, WheelState};
use tirelab_core::thermal::WHEEL_TEMPERATURES;
use tirelab_core::{Inputs, Outputs, Sample, ThermalConfig, ThermalModel, INPUT_CHANNELS, LAYER_NAMES, N_LAYERS, PATCH_NAMES};

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The arrays of a mapping `name -> 1-D float64 array`, in the order of
/// `names`; an unknown or missing name, or arrays of different lengths, are
/// errors naming the input.
fn named_arrays<'py>(inputs: &Bound<'py, PyDict>, names: &[&str], what: &str) -> PyResult<Vec<PyReadonlyArray1<'py, f64>>> {
    let mut found: Vec<Option<PyReadonlyArray1<'py, f64>>> = names.iter().map(|_| None).collect();
    for (key, value) in inputs.iter() {
        let key: String = key.extract().map_err(|_| value_error(format!("{what}: input names must be strings")))?;
        let i = names.iter().position(|n| *n == key).ok_or_else(|| {
            value_error(format!("{what}: unknown input '{key}' (the inputs are {})", names.join(" ")))
        })?;
        let array = value
            .extract::<PyReadonlyArray1<'py, f64>>()
            .map_err(|_| value_error(format!("{what}: input '{key}' must be a 1-D float64 array")))?;
        found[i] = Some(array);
    }
    let arrays = found
        .into_iter()
        .zip(names)
        .map(|(a, n)| a.ok_or_else(|| value_error(format!("{what}: input '{n}' is missing"))))
        .collect::<PyResult<Vec<_>>>()?;
    let len = arrays.first().map_or(0, |a| a.len().unwrap_or(0));
    for (a, n) in arrays.iter().zip(names) {
        if a.len()? != len {
            return Err(value_error(format!("{what}: input '{n}' has {} values, '{}' has {len}", a.len()?, names[0])));
        }
    }
    Ok(arrays)
}

fn slices<'a>(arrays: &'a [PyReadonlyArray1<'_, f64>]) -> PyResult<Vec<&'a [f64]>> {
    arrays.iter().map(|a| a.as_slice().map_err(PyErr::from)).collect()
}

/// The input series of a stepper: a mapping with `t` and every input
/// channel (tirelab_core::INPUT_CHANNELS), each a 1-D float64 array.
fn input_arrays<'py>(inputs: &Bound<'py, PyDict>) -> PyResult<Vec<(String, PyReadonlyArray1<'py, f64>)>> {
    inputs
        .iter()
        .map(|(k, v)| {
            let name: String = k.extract().map_err(|_| value_error("input channel names must be strings"))?;
            let array = v
                .extract::<PyReadonlyArray1<'py, f64>>()
                .map_err(|_| value_error(format!("input channel '{name}': must be a 1-D float64 array")))?;
            Ok((name, array))
        })
        .collect()
}

fn input_series<'a>(arrays: &'a [(String, PyReadonlyArray1<'_, f64>)]) -> PyResult<Inputs<'a>> {
    let named = arrays.iter().map(|(n, a)| Ok((n.as_str(), a.as_slice()?))).collect::<PyResult<Vec<_>>>()?;
    Inputs::from_named(named).map_err(value_error)
}

/// Outputs as named arrays: `t`, `layers` (rows x LAYER_NAMES), `ribs`
/// (rows x ribs x LAYER_NAMES), the inner air, and `energy` and `patch` as
/// mappings of name to array.
fn outputs_dict<'py>(py: Python<'py>, out: Outputs, ribs: usize, sensor_names: &[&str]) -> PyResult<Bound<'py, PyDict>> {
    let n = out.t.len();
    let d = PyDict::new(py);
    d.set_item("t", out.t.into_pyarray(py))?;
    d.set_item("layers", PyArray1::from_vec(py, out.layers).reshape([n, N_LAYERS])?)?;
    d.set_item("ribs", PyArray1::from_vec(py, out.ribs).reshape([n, ribs, N_LAYERS])?)?;
    d.set_item("inner_air_temperature", out.inner_air_temperature.into_pyarray(py))?;
    d.set_item("inner_air_pressure", out.inner_air_pressure.into_pyarray(py))?;
    d.set_item("energy", columns_dict(py, &out.energy, &Energy::NAMES)?)?;
    d.set_item("patch", columns_dict(py, &out.patch, &PATCH_NAMES)?)?;
    let ir = out.infrared.len() / n.max(1);
    d.set_item("infrared", PyArray1::from_vec(py, out.infrared).reshape([n, ir])?)?;
    d.set_item("sensors", columns_dict(py, &out.sensors, sensor_names)?)?;
    // Without a wheel the record holds none of its temperatures.
    let wheel = if out.wheel.is_empty() { PyDict::new(py) } else { columns_dict(py, &out.wheel, &WHEEL_TEMPERATURES)? };
    d.set_item("wheel", wheel)?;
    Ok(d)
}

/// Row-major records of `names.len()` values -> {name: column}.
fn columns_dict<'py>(py: Python<'py>, rows: &[f64], names: &[&str]) -> PyResult<Bound<'py, PyDict>> {
    let m = names.len();
    let d = PyDict::new(py);
    for (j, name) in names.iter().enumerate() {
        let column: Vec<f64> = rows.chunks_exact(m).map(|r| r[j]).collect();
        d.set_item(*name, column.into_pyarray(py))?;
    }
    Ok(d)
}

/// Cell temperatures of a thermal model, K, shape (ribs, sectors, nodes).
fn temperatures_array<'py>(py: Python<'py>, m: &ThermalModel) -> PyResult<Bound<'py, PyAny>> {
    let (ny, ns, nz) = m.shape();
    Ok(PyArray1::from_vec(py, m.temperatures()).reshape([ny, ns, nz])?.into_any())
}

/// Cumulative energies of a thermal model, J, keyed by Energy::NAMES.
fn energy_dict<'py>(py: Python<'py>, m: &ThermalModel) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in Energy::NAMES.iter().zip(m.energy().as_array()) {
        d.set_item(*k, v)?;
    }
    Ok(d)
}

fn step_error(e: tirelab_core::StepError) -> PyErr {
    // A step error carries its time, so that Python can name the telemetry row.
    PyRuntimeError::new_err((e.t, e.message))
}

/// The thermal model of one tire, advanced in Rust over whole input series.
#[pyclass(module = "tirelab._core")]
struct ThermalStepper {
    model: ThermalModel,
    out: Outputs,
}

#[pymethods]
impl ThermalStepper {
    /// `config_json`: a ThermalConfig (see `config_schema`); `t0`: start time, s.
    #[new]
    fn new(config_json: &str, t0: f64) -> PyResult<Self> {
        let cfg = ThermalConfig::from_json(config_json).map_err(value_error)?;
        let model = ThermalModel::new(cfg, t0).map_err(value_error)?;
        Ok(Self { model, out: Outputs::default() })
    }

    /// Advances `n_steps` steps on the sampled inputs (a mapping of `t` and
    /// every name of INPUT_CHANNELS to arrays of one length, SI), recording
    /// every `output_every`.
    #[pyo3(signature = (inputs, n_steps, output_every, reserve_rows = 0))]
    fn run(
        &mut self,
        py: Python<'_>,
        inputs: &Bound<'_, PyDict>,
        n_steps: usize,
        output_every: usize,
        reserve_rows: usize,
    ) -> PyResult<()> {
        let arrays = input_arrays(inputs)?;
        let inputs = input_series(&arrays)?;
        self.model.reserve(&mut self.out, reserve_rows).map_err(value_error)?;
        let (model, out) = (&mut self.model, &mut self.out);
        py.allow_threads(|| model.run(&inputs, n_steps, output_every, out)).map_err(step_error)
    }

    /// One step for co-simulation: every INPUT_CHANNELS name as a keyword, SI.
    #[pyo3(signature = (**sample))]
    fn step(&mut self, sample: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let mut values = Vec::new();
        if let Some(d) = sample {
            for (k, v) in d.iter() {
                values.push((k.extract::<String>()?, v.extract::<f64>()?));
            }
        }
        let u = Sample::from_named(values.iter().map(|(k, v)| (k.as_str(), *v))).map_err(value_error)?;
        self.model.step(&u).map_err(step_error)
    }

    /// The recorded outputs so far, as named numpy arrays; clears the record.
    fn take_outputs<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        outputs_dict(py, std::mem::take(&mut self.out), self.model.shape().0, self.model.sensor_channels())
    }

    /// Cell temperatures, K, shape (ribs, sectors, nodes).
    fn temperatures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        temperatures_array(py, &self.model)
    }

    /// The wheel's temperatures, K: sidewall cells (left, then right, from the
    /// band's edge) and the rim; empty without a wheel.
    fn wheel_state(&self) -> Vec<f64> {
        self.model.wheel_state()
    }

    fn node_depths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.model.node_depths().into_pyarray(py)
    }

    /// The layer of each radial node, as an index into LAYER_NAMES.
    fn node_layers(&self) -> Vec<usize> {
        self.model.node_layers().to_vec()
    }

    fn rib_centres<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.model.rib_centres().into_pyarray(py)
    }

    /// Cumulative energies, J, keyed by ENERGY_TERMS.
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        energy_dict(py, &self.model)
    }

    fn energy_residual(&self) -> f64 {
        self.model.energy_residual()
    }

    /// Computational cells (lateral cells x sectors x radial nodes).
    fn cell_count(&self) -> usize {
        self.model.cell_count()
    }

    #[getter]
    fn time(&self) -> f64 {
        self.model.time()
    }

    #[getter]
    fn inner_air_temperature(&self) -> f64 {
        self.model.inner_air_temperature()
    }

    #[getter]
    fn inner_air_pressure(&self) -> f64 {
        self.model.inner_air_pressure()
    }
}

/// Mechanics and thermal model in one Rust loop (tirelab_core::coupled).
#[pyclass(module = "tirelab._core")]
struct CoupledStepper {
    model: CoupledModel,
    out: Outputs,
    mech: Vec<TireOutput>,
}

#[pymethods]
impl CoupledStepper {
    /// `thermal_json`: a ThermalConfig, `coupled_json`: a CoupledConfig (see `config_schema`).
    #[new]
    fn new(thermal_json: &str, coupled_json: &str, t0: f64) -> PyResult<Self> {
        let cfg = ThermalConfig::from_json(thermal_json).map_err(value_error)?;
        let ccfg = CoupledConfig::from_json(coupled_json).map_err(value_error)?;
        let thermal = ThermalModel::new(cfg, t0).map_err(value_error)?;
        let model = CoupledModel::new(thermal, ccfg).map_err(value_error)?;
        Ok(Self { model, out: Outputs::default(), mech: Vec::new() })
    }

    /// As `ThermalStepper.run`; the kinematics' Fx and Fy are replaced by the mechanics'.
    #[pyo3(signature = (inputs, n_steps, output_every, reserve_rows = 0))]
    fn run(
        &mut self,
        py: Python<'_>,
        inputs: &Bound<'_, PyDict>,
        n_steps: usize,
        output_every: usize,
        reserve_rows: usize,
    ) -> PyResult<()> {
        let arrays = input_arrays(inputs)?;
        let inputs = input_series(&arrays)?;
        self.model.thermal().reserve(&mut self.out, reserve_rows).map_err(value_error)?;
        self.mech
            .try_reserve(reserve_rows)
            .map_err(|_| value_error(format!("output: cannot reserve memory for {reserve_rows} rows of the tire's outputs")))?;
        let (model, out, mech) = (&mut self.model, &mut self.out, &mut self.mech);
        py.allow_threads(|| model.run(&inputs, n_steps, output_every, out, mech)).map_err(step_error)
    }

    /// As `ThermalStepper.take_outputs`, plus `mechanics`: {TIRE_OUTPUTS
    /// name: array}, the tire's output over each recorded thermal step.
    fn take_outputs<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = outputs_dict(py, std::mem::take(&mut self.out), self.model.thermal().shape().0, self.model.thermal().sensor_channels())?;
        let rows: Vec<f64> = std::mem::take(&mut self.mech).iter().flat_map(|r| r.as_array()).collect();
        d.set_item("mechanics", columns_dict(py, &rows, &TireOutput::NAMES)?)?;
        Ok(d)
    }

    fn temperatures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        temperatures_array(py, self.model.thermal())
    }

    /// The wheel's temperatures, K (as ThermalStepper.wheel_state).
    fn wheel_state(&self) -> Vec<f64> {
        self.model.thermal().wheel_state()
    }

    #[getter]
    fn inner_air_temperature(&self) -> f64 {
        self.model.thermal().inner_air_temperature()
    }

    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        energy_dict(py, self.model.thermal())
    }

    fn node_layers(&self) -> Vec<usize> {
        self.model.thermal().node_layers().to_vec()
    }

    fn node_depths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.model.thermal().node_depths().into_pyarray(py)
    }

    fn rib_centres<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.model.thermal().rib_centres().into_pyarray(py)
    }

    fn energy_residual(&self) -> f64 {
        self.model.thermal().energy_residual()
    }

    fn cell_count(&self) -> usize {
        self.model.thermal().cell_count()
    }

    #[getter]
    fn time(&self) -> f64 {
        self.model.thermal().time()
    }
}

/// The brush model alone, stepped over input arrays in Rust.
#[pyclass(module = "tirelab._core")]
struct BrushStepper {
    model: BrushModel,
}

#[pymethods]
impl BrushStepper {
    /// `params_json`: a BrushParams (see `config_schema`).
    #[new]
    fn new(params_json: &str) -> PyResult<Self> {
        let p = BrushParams::from_json(params_json).map_err(value_error)?;
        Ok(Self { model: BrushModel::new(p).map_err(value_error)? })
    }

    /// Steps of `dt` over the inputs (a mapping of every BRUSH_INPUTS name to
    /// arrays of one length); returns {BRUSH_OUTPUTS name: array}.
    fn run<'py>(&mut self, py: Python<'py>, inputs: &Bound<'py, PyDict>, dt: f64) -> PyResult<Bound<'py, PyDict>> {
        let arrays = named_arrays(inputs, &BrushInput::NAMES, "BrushStepper.run")?;
        let cols = slices(&arrays)?;
        let n = cols[0].len();
        let m = BrushOutput::NAMES.len();
        let mut out = vec![0.0; n * m];
        let model = &mut self.model;
        py.allow_threads(|| {
            for (i, row) in out.chunks_exact_mut(m).enumerate() {
                let u = BrushInput::from_array(std::array::from_fn(|k| cols[k][i]));
                row.copy_from_slice(&model.step(&u, dt).as_array());
            }
        });
        columns_dict(py, &out, &BrushOutput::NAMES)
    }
}

/// A Magic Formula 6.1 / 6.2 tire, evaluated over whole arrays in Rust.
#[pyclass(module = "tirelab._core", name = "MagicFormula")]
struct PyMagicFormula {
    mf: mf::MagicFormula,
}

fn magic_formula(params_json: &str) -> PyResult<mf::MagicFormula> {
    let p = MfParams::from_json(params_json).map_err(value_error)?;
    mf::MagicFormula::new(p).map_err(value_error)
}

#[pymethods]
impl PyMagicFormula {
    /// `params_json`: the coefficients, keyed as in a `.tir` file (MfParams).
    #[new]
    fn new(params_json: &str) -> PyResult<Self> {
        Ok(Self { mf: magic_formula(params_json)? })
    }

    /// Steady-state forces and moments over the inputs (a mapping of the
    /// MF_INPUTS names to arrays of one length; without `omega`, each point
    /// rolls freely at its slip). Returns {MF_OUTPUTS name: array} and the
    /// clamped-limit bits per point (MF_LIMIT_NAMES).
    #[pyo3(signature = (inputs, limits = true, alpha_star = true))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        inputs: &Bound<'py, PyDict>,
        limits: bool,
        alpha_star: bool,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyArray1<u32>>)> {
        let names = if inputs.contains("omega")? { &MfInput::NAMES[..] } else { &MfInput::NAMES[..6] };
        let arrays = named_arrays(inputs, names, "MagicFormula.evaluate")?;
        let cols = slices(&arrays)?;
        let n = cols[0].len();
        let mode = Mode { limits, alpha_star };
        let m = MfOutput::NAMES.len();
        let mut out = vec![0.0; n * m];
        let mut clamped = vec![0u32; n];
        py.allow_threads(|| {
            for (i, row) in out.chunks_exact_mut(m).enumerate() {
                let u = MfInput {
                    fz: cols[0][i],
                    kappa: cols[1][i],
                    alpha: cols[2][i],
                    gamma: cols[3][i],
                    vx: cols[4][i],
                    pressure: cols[5][i],
                    omega: cols.get(6).map(|c| c[i]),
                };
                let o = self.mf.evaluate(&u, mode);
                row.copy_from_slice(&o.as_array());
                clamped[i] = o.clamped;
            }
        });
        Ok((columns_dict(py, &out, &MfOutput::NAMES)?, clamped.into_pyarray(py)))
    }

    /// Fx, Fy, Mz only (the combined-slip fast path) over the inputs (every
    /// MF_INPUTS name but omega), as three arrays.
    #[allow(clippy::type_complexity)]
    #[pyo3(signature = (inputs, limits = true, alpha_star = true))]
    fn forces<'py>(
        &self,
        py: Python<'py>,
        inputs: &Bound<'py, PyDict>,
        limits: bool,
        alpha_star: bool,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        let arrays = named_arrays(inputs, &MfInput::NAMES[..6], "MagicFormula.forces")?;
        let cols: [&[f64]; 6] = slices(&arrays)?.try_into().expect("6 inputs");
        let n = cols[0].len();
        let mode = Mode { limits, alpha_star };
        let (mut fx, mut fy, mut mz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        py.allow_threads(|| self.mf.forces_batch(cols, mode, &mut fx, &mut fy, &mut mz));
        Ok((fx.into_pyarray(py), fy.into_pyarray(py), mz.into_pyarray(py)))
    }

    /// Vertical force from the deflection over the inputs (a mapping of the
    /// MF_VERTICAL_INPUTS names to arrays of one length; without `omega`, the
    /// wheel rolls freely).
    fn vertical_force<'py>(&self, py: Python<'py>, inputs: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let all = &mf::VERTICAL_FORCE_INPUTS;
        let names = if inputs.contains("omega")? { &all[..] } else { &all[..6] };
        let arrays = named_arrays(inputs, names, "MagicFormula.vertical_force")?;
        let c = slices(&arrays)?;
        let fz: Vec<f64> = (0..c[0].len())
            .map(|i| {
                let u = MfInput { gamma: c[1][i], omega: c.get(6).map(|w| w[i]), ..MfInput::at(0.0, c[2][i], c[3][i]) };
                self.mf.vertical_force(&u, c[0][i], c[4][i], c[5][i])
            })
            .collect();
        Ok(fz.into_pyarray(py))
    }

    /// Crown contour: lateral contact offset and contact radius at camber gamma.
    fn contour(&self, gamma: f64) -> (f64, f64) {
        self.mf.contour(gamma)
    }
}

/// The Magic Formula stepped in time with first-order slip relaxation, for
/// simulation loops driven from Python (one call per step): the tire
/// component's mechanics (tirelab_core::tire::Mechanics) without a thermal
/// model, so the same substeps and relaxation.
#[pyclass(module = "tirelab._core")]
struct MfStepper {
    mechanics: Mechanics,
    radius: f64,
    inflpres: f64,
}

#[pymethods]
impl MfStepper {
    #[new]
    #[pyo3(signature = (params_json, limits = true, alpha_star = true))]
    fn new(params_json: &str, limits: bool, alpha_star: bool) -> PyResult<Self> {
        let p = MfParams::from_json(params_json).map_err(value_error)?;
        let (radius, inflpres) = (p.unloaded_radius, p.inflpres);
        let mechanics = Mechanics::magic_formula(p, Mode { limits, alpha_star }, true, Rates::default()).map_err(value_error)?;
        Ok(Self { mechanics, radius, inflpres })
    }

    /// Advances dt with the wheel slips given (in substeps of at most 1 ms
    /// and half of sigma / |vx|); returns {MF_OUTPUTS name: value} of the
    /// last substep, at the lagged contact slips, plus those slips as
    /// `kappa_contact` and `alpha_contact`. `pressure` None: INFLPRES of the
    /// file. The wheel spins at the slip ratio with the effective rolling radius.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (dt, fz, kappa, alpha, gamma, vx, pressure = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        dt: f64,
        fz: f64,
        kappa: f64,
        alpha: f64,
        gamma: f64,
        vx: f64,
        pressure: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(value_error(format!("MfStepper.step: dt = {dt} must be finite and positive")));
        }
        let w = WheelState { fz, vx, slip_ratio: kappa, slip_angle: alpha, camber: gamma, t_air: 0.0, t_track: 0.0 };
        let c = Contact { grip: 1.0, p_gauge: pressure.unwrap_or(self.inflpres), patch: None, radius: self.radius, normal_spin: None };
        self.mechanics.advance(&w, &c, dt);
        let last = self.mechanics.last_mf().expect("a Magic Formula");
        let d = PyDict::new(py);
        for (k, v) in MfOutput::NAMES.iter().zip(last.as_array()) {
            d.set_item(*k, v)?;
        }
        let (kappa, alpha) = self.mechanics.contact_slips().expect("a Magic Formula");
        d.set_item("kappa_contact", kappa)?;
        d.set_item("alpha_contact", alpha)?;
        Ok(d)
    }
}

/// The wheel state of a step from keyword arguments: every WHEEL_INPUTS name once.
fn wheel_state(what: &str, sample: Option<&Bound<'_, PyDict>>) -> PyResult<WheelState> {
    let mut v = [None; WheelState::NAMES.len()];
    if let Some(d) = sample {
        for (k, x) in d.iter() {
            let k = k.downcast::<PyString>().map_err(|_| value_error(format!("{what}: input names must be strings")))?;
            let name = k.to_str()?;
            let i = WheelState::NAMES.iter().position(|n| *n == name).ok_or_else(|| {
                value_error(format!("{what}: unknown input '{name}' (the inputs are {})", WheelState::NAMES.join(" ")))
            })?;
            v[i] = Some(x.extract::<f64>().map_err(|_| value_error(format!("{what}: input '{name}' must be a number")))?);
        }
    }
    let mut out = [0.0; WheelState::NAMES.len()];
    for (i, x) in v.iter().enumerate() {
        out[i] = x.ok_or_else(|| value_error(format!("{what}: input '{}' is missing", WheelState::NAMES[i])))?;
    }
    Ok(WheelState::from_array(out))
}

fn output_dict<'py>(py: Python<'py>, o: &TireOutput) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in TireOutput::NAMES.iter().zip(o.as_array()) {
        d.set_item(*k, v)?;
    }
    Ok(d)
}

fn energies_dict<'py>(py: Python<'py>, (sliding, tread): (f64, f64)) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("sliding", sliding)?;
    d.set_item("tread", tread)?;
    Ok(d)
}

fn component(thermal_json: &str, coupled_json: &str, t0: f64) -> PyResult<TireComponent> {
    let cfg = ThermalConfig::from_json(thermal_json).map_err(value_error)?;
    let ccfg = CoupledConfig::from_json(coupled_json).map_err(value_error)?;
    let thermal = ThermalModel::new(cfg, t0).map_err(value_error)?;
    TireComponent::new(thermal, ccfg).map_err(value_error)
}

/// One tire as a component (tirelab_core::tire): one call per step of the
/// vehicle model, the wheel state by name in, the tire's output by name out.
#[pyclass(module = "tirelab._core")]
struct TireStepper {
    tire: TireComponent,
}

#[pymethods]
impl TireStepper {
    /// `thermal_json`: a ThermalConfig, `coupled_json`: a CoupledConfig; `t0`: start time, s.
    #[new]
    fn new(thermal_json: &str, coupled_json: &str, t0: f64) -> PyResult<Self> {
        Ok(Self { tire: component(thermal_json, coupled_json, t0)? })
    }

    /// Advances `dt` at the wheel state (every WHEEL_INPUTS name as a
    /// keyword, SI); returns {TIRE_OUTPUTS name: value}.
    #[pyo3(signature = (dt, **wheel))]
    fn step<'py>(&mut self, py: Python<'py>, dt: f64, wheel: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyDict>> {
        let w = wheel_state("TireStepper.step", wheel)?;
        let o = *self.tire.step(&w, dt).map_err(step_error)?;
        output_dict(py, &o)
    }

    /// Cumulative energies of the thermal model, J, keyed by ENERGY_TERMS.
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        energy_dict(py, self.tire.thermal())
    }

    /// Energy the mechanics dissipated, J: `sliding` (at the road) and `tread`.
    fn dissipated_energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        energies_dict(py, self.tire.dissipated_energy())
    }

    /// Energy handed to the thermal model so far, J (`sliding`, `tread`).
    fn handed_energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        energies_dict(py, self.tire.handed_energy())
    }

    fn temperatures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        temperatures_array(py, self.tire.thermal())
    }

    /// The wheel's temperatures, K (as ThermalStepper.wheel_state).
    fn wheel_state(&self) -> Vec<f64> {
        self.tire.thermal().wheel_state()
    }

    fn energy_residual(&self) -> f64 {
        self.tire.thermal().energy_residual()
    }

    #[getter]
    fn time(&self) -> f64 {
        self.tire.time()
    }

    #[getter]
    fn thermal_steps(&self) -> u64 {
        self.tire.thermal_steps()
    }
}

/// Two tires (front and rear) stepped together: one call per step for both.
#[pyclass(module = "tirelab._core")]
struct TirePairStepper {
    pair: TirePair,
}

#[pymethods]
impl TirePairStepper {
    #[new]
    fn new(front_thermal_json: &str, front_coupled_json: &str, rear_thermal_json: &str, rear_coupled_json: &str, t0: f64) -> PyResult<Self> {
        let front = component(front_thermal_json, front_coupled_json, t0).map_err(|e| value_error(format!("front: {e}")))?;
        let rear = component(rear_thermal_json, rear_coupled_json, t0).map_err(|e| value_error(format!("rear: {e}")))?;
        Ok(Self { pair: TirePair { front, rear } })
    }

    /// Advances both tires by `dt`, each at its wheel state (a mapping of
    /// every WHEEL_INPUTS name to a number); returns their outputs
    /// ({TIRE_OUTPUTS name: value}, front then rear).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        dt: f64,
        front: &Bound<'py, PyDict>,
        rear: &Bound<'py, PyDict>,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let wf = wheel_state("TirePairStepper.step front", Some(front))?;
        let wr = wheel_state("TirePairStepper.step rear", Some(rear))?;
        let (f, r) = self.pair.step(&wf, &wr, dt).map_err(step_error)?;
        Ok((output_dict(py, &f)?, output_dict(py, &r)?))
    }

    /// Cumulative thermal energies of one tire ("front" or "rear"), J.
    fn energy<'py>(&self, py: Python<'py>, tire: &str) -> PyResult<Bound<'py, PyDict>> {
        energy_dict(py, self.which(tire)?.thermal())
    }

    fn dissipated_energy<'py>(&self, py: Python<'py>, tire: &str) -> PyResult<Bound<'py, PyDict>> {
        energies_dict(py, self.which(tire)?.dissipated_energy())
    }

    #[getter]
    fn time(&self) -> f64 {
        self.pair.front.time()
    }
}

impl TirePairStepper {
    fn which(&self, tire: &str) -> PyResult<&TireComponent> {
        Ok(if is_rear(tire)? { &self.pair.rear } else { &self.pair.front })
    }
}

/// Both wheels of a MuJoCo bike model on a flat road: one call per step
/// reads the bodies' state arrays of `mjData` and writes the road's forces
/// on the wheels into its `xfrc_applied`.
#[pyclass(module = "tirelab._core")]
struct Wheels {
    wheels: tirelab_core::vehicle::wheels::Wheels,
}

fn rows<'a>(a: &'a PyReadonlyArray2<'_, f64>, name: &str, width: usize, min_rows: usize) -> PyResult<&'a [f64]> {
    use numpy::PyUntypedArrayMethods;
    let shape = a.shape();
    if shape[1] != width || shape[0] < min_rows {
        return Err(value_error(format!("{name}: shape {shape:?}, expected at least {min_rows} rows of {width}")));
    }
    a.as_slice().map_err(|_| value_error(format!("{name}: not a C-contiguous array")))
}

/// MuJoCo's state arrays of at least `n` bodies, borrowed as the core reads
/// them (the root's subtree centre of mass: row 1, the bike's free body).
#[allow(clippy::too_many_arguments)]
fn body_states<'a>(
    xpos: &'a PyReadonlyArray2<'_, f64>,
    xmat: &'a PyReadonlyArray2<'_, f64>,
    xipos: &'a PyReadonlyArray2<'_, f64>,
    cvel: &'a PyReadonlyArray2<'_, f64>,
    subtree_com: &'a PyReadonlyArray2<'_, f64>,
    qvel: &'a PyReadonlyArray1<'_, f64>,
    n: usize,
) -> PyResult<tirelab_core::vehicle::multibody::BodyStates<'a>> {
    let c = rows(subtree_com, "subtree_com", 3, 2)?;
    Ok(tirelab_core::vehicle::multibody::BodyStates {
        xpos: rows(xpos, "xpos", 3, n)?,
        xmat: rows(xmat, "xmat", 9, n)?,
        xipos: rows(xipos, "xipos", 3, n)?,
        cvel: rows(cvel, "cvel", 6, n)?,
        root_com: [c[3], c[4], c[5]],
        qvel: qvel.as_slice().map_err(|_| value_error("qvel: not a C-contiguous array"))?,
    })
}

/// "front" or "rear": whether it is the rear.
fn is_rear(tire: &str) -> PyResult<bool> {
    match tire {
        "front" => Ok(false),
        "rear" => Ok(true),
        _ => Err(value_error(format!("tire '{tire}': 'front' or 'rear'"))),
    }
}

#[pymethods]
impl Wheels {
    #[new]
    fn new(config_json: &str) -> PyResult<Self> {
        let cfg: tirelab_core::vehicle::wheels::WheelsConfig =
            tirelab_core::contract::from_json("wheels", config_json).map_err(value_error)?;
        Ok(Self { wheels: tirelab_core::vehicle::wheels::Wheels::new(&cfg).map_err(value_error)? })
    }

    /// Writes the road's force on each wheel (at its contact point) into
    /// the wheels' rows of `xfrc_applied`; returns each wheel's deflection
    /// into the road, m (front, rear; NaN where the wheel lies flat).
    #[allow(clippy::too_many_arguments)]
    fn apply(
        &self,
        xpos: PyReadonlyArray2<'_, f64>,
        xmat: PyReadonlyArray2<'_, f64>,
        xipos: PyReadonlyArray2<'_, f64>,
        cvel: PyReadonlyArray2<'_, f64>,
        subtree_com: PyReadonlyArray2<'_, f64>,
        qvel: PyReadonlyArray1<'_, f64>,
        mut xfrc_applied: PyReadwriteArray2<'_, f64>,
    ) -> PyResult<(f64, f64)> {
        use numpy::PyUntypedArrayMethods;
        let (body, dof) = self.wheels.extent();
        let n = body + 1;
        let states = body_states(&xpos, &xmat, &xipos, &cvel, &subtree_com, &qvel, n)?;
        if states.qvel.len() <= dof {
            return Err(value_error(format!("qvel: {} entries, the wheels read entry {dof}", states.qvel.len())));
        }
        if xfrc_applied.shape() != [states.xpos.len() / 3, 6] {
            return Err(value_error(format!("xfrc_applied: shape {:?}, expected [{}, 6]", xfrc_applied.shape(), states.xpos.len() / 3)));
        }
        let out = xfrc_applied.as_slice_mut().map_err(|_| value_error("xfrc_applied: not a C-contiguous array"))?;
        let [f, r] = self.wheels.apply(&states, out);
        let deflection = |c: Option<tirelab_core::vehicle::contact::Contact>| c.map_or(f64::NAN, |c| c.deflection);
        Ok((deflection(f), deflection(r)))
    }
}

/// A whole bike's forces, one call per step: the rider, both coupled tires
/// on the road, drive, brakes and aero, from and into a MuJoCo model's data.
#[pyclass(module = "tirelab._core")]
struct BikeStepper {
    bike: tirelab_core::vehicle::bike::BikeModel,
}

#[pymethods]
impl BikeStepper {
    #[new]
    fn new(config_json: &str, front_thermal_json: &str, front_coupled_json: &str, rear_thermal_json: &str, rear_coupled_json: &str, t0: f64) -> PyResult<Self> {
        let cfg: tirelab_core::vehicle::bike::BikeConfig = tirelab_core::contract::from_json("bike", config_json).map_err(value_error)?;
        let front = component(front_thermal_json, front_coupled_json, t0).map_err(|e| value_error(format!("front: {e}")))?;
        let rear = component(rear_thermal_json, rear_coupled_json, t0).map_err(|e| value_error(format!("rear: {e}")))?;
        Ok(Self { bike: tirelab_core::vehicle::bike::BikeModel::new(cfg, front, rear).map_err(value_error)? })
    }

    /// The bike's forces over the next step `dt` into `qfrc_applied` and
    /// `xfrc_applied`, from the state MuJoCo computed (after `mj_step1`);
    /// None, or (t, reason) once the ride has crashed.
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        xpos: PyReadonlyArray2<'_, f64>,
        xmat: PyReadonlyArray2<'_, f64>,
        xipos: PyReadonlyArray2<'_, f64>,
        cvel: PyReadonlyArray2<'_, f64>,
        subtree_com: PyReadonlyArray2<'_, f64>,
        qpos: PyReadonlyArray1<'_, f64>,
        qvel: PyReadonlyArray1<'_, f64>,
        mut qfrc_applied: numpy::PyReadwriteArray1<'_, f64>,
        mut xfrc_applied: PyReadwriteArray2<'_, f64>,
        dt: f64,
    ) -> PyResult<Option<(f64, String)>> {
        let n = body_count(&xpos)?;
        let states = body_states(&xpos, &xmat, &xipos, &cvel, &subtree_com, &qvel, n)?;
        let qpos = qpos.as_slice().map_err(|_| value_error("qpos: not a C-contiguous array"))?;
        let (bodies, dofs, qposes) = self.bike.extent();
        if n < bodies || states.qvel.len() < dofs || qpos.len() < qposes {
            return Err(value_error(format!(
                "the arrays are smaller than the bike's model: {n} bodies, {} dofs, {} qpos; it reads {bodies}, {dofs}, {qposes}",
                states.qvel.len(),
                qpos.len()
            )));
        }
        let qfrc = qfrc_applied.as_slice_mut().map_err(|_| value_error("qfrc_applied: not a C-contiguous array"))?;
        if qfrc.len() != states.qvel.len() {
            return Err(value_error("qfrc_applied: not the length of qvel"));
        }
        let xfrc = xfrc_applied.as_slice_mut().map_err(|_| value_error("xfrc_applied: not a C-contiguous array"))?;
        if xfrc.len() != 6 * n {
            return Err(value_error("xfrc_applied: not 6 per body"));
        }
        let crash = self.bike.step(&states, qpos, qfrc, xfrc, dt).map_err(step_error)?;
        Ok(crash.map(|c| (c.t, c.reason.clone())))
    }

    /// The bike's forces without its rider at the state MuJoCo computed
    /// (after `mj_fwdVelocity`) with the tires at the contact slips
    /// `contact_slips` ((kappa', alpha') front, rear) and the drive torque
    /// `wheel_torque` (N m, 0 or more) into `xfrc_applied` (`qfrc_applied`
    /// is the caller's); nothing is stepped. Returns the contact slips'
    /// rates (1/s) and the wheels' own slips, each ((kappa, alpha) front, rear).
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::type_complexity)]
    fn forces_at_contact_slips(
        &self,
        xpos: PyReadonlyArray2<'_, f64>,
        xmat: PyReadonlyArray2<'_, f64>,
        xipos: PyReadonlyArray2<'_, f64>,
        cvel: PyReadonlyArray2<'_, f64>,
        subtree_com: PyReadonlyArray2<'_, f64>,
        qvel: PyReadonlyArray1<'_, f64>,
        mut xfrc_applied: PyReadwriteArray2<'_, f64>,
        contact_slips: [[f64; 2]; 2],
        wheel_torque: f64,
    ) -> PyResult<([[f64; 2]; 2], [[f64; 2]; 2])> {
        let n = body_count(&xpos)?;
        let states = body_states(&xpos, &xmat, &xipos, &cvel, &subtree_com, &qvel, n)?;
        let (bodies, dofs, _) = self.bike.extent();
        if n < bodies || states.qvel.len() < dofs {
            return Err(value_error(format!(
                "the arrays are smaller than the bike's model: {n} bodies, {} dofs; it reads {bodies}, {dofs}",
                states.qvel.len()
            )));
        }
        let xfrc = xfrc_applied.as_slice_mut().map_err(|_| value_error("xfrc_applied: not a C-contiguous array"))?;
        if xfrc.len() != 6 * n {
            return Err(value_error("xfrc_applied: not 6 per body"));
        }
        let out = self.bike.forces_at_contact_slips(&states, contact_slips, wheel_torque, xfrc).map_err(step_error)?;
        Ok((out.rates, out.wheel_slips))
    }

    /// The recorded channels: the vehicle's (VEHICLE_CHANNELS) and each
    /// tire's (RIDE_TIRE_CHANNELS), one row per record.
    fn records<'py>(&self, py: Python<'py>) -> [Bound<'py, PyArray1<f64>>; 3] {
        let b = &self.bike;
        [&b.vehicle, &b.tires[0], &b.tires[1]].map(|r| r.clone().into_pyarray(py))
    }

    /// Cumulative energies of one tire ("front" or "rear"): dissipated by its mechanics, J.
    fn dissipated_energy<'py>(&self, py: Python<'py>, tire: &str) -> PyResult<Bound<'py, PyDict>> {
        energies_dict(py, self.bike.tire(is_rear(tire)?).dissipated_energy())
    }

    #[getter]
    fn time(&self) -> f64 {
        self.bike.time()
    }

    /// Arc length along the path at the nearest point, and the path's length, m.
    #[getter]
    fn station(&self) -> f64 {
        self.bike.station()
    }

    #[getter]
    fn path_length(&self) -> f64 {
        self.bike.path_length()
    }

    /// The work of each applied force so far, J (WORK_NAMES: each tire, the
    /// chain on the wheel and on the frame, aero, the rider's steering, each brake).
    fn work<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, w) in tirelab_core::vehicle::bike::WORK_NAMES.iter().zip(self.bike.work()) {
            d.set_item(name, w)?;
        }
        Ok(d)
    }

    /// Wall time spent in the core's step so far: (rider, tires with their
    /// thermal steps, the rest), s.
    fn timing(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.bike.timing();
        (a, b, c)
    }

    /// The rider's preview has reached the path's end: the maneuver is over.
    #[getter]
    fn finished(&self) -> bool {
        self.bike.finished()
    }
}

/// The number of bodies: the rows of MuJoCo's (nbody, 3) `xpos`.
fn body_count(xpos: &PyReadonlyArray2<'_, f64>) -> PyResult<usize> {
    use numpy::PyUntypedArrayMethods;
    let shape = xpos.shape();
    if shape[1] != 3 {
        return Err(value_error(format!("xpos: shape {shape:?}, expected rows of 3")));
    }
    Ok(shape[0])
}

/// Every coefficient name the Magic Formula reads, as in a `.tir` file.
#[pyfunction]
fn mf_parameter_names() -> Vec<&'static str> {
    mf::PARAMETER_NAMES.to_vec()
}

/// What a needle probe reads at `depth` (m) in a profile of node-centre
/// `depths` (ascending, m) and `temps` (K): the core's rule
/// (`thermal::sensors::needle_probe`), for a state read after a run.
#[pyfunction]
fn needle_probe(depths: Vec<f64>, temps: Vec<f64>, depth: f64) -> PyResult<f64> {
    if depths.is_empty() || depths.len() != temps.len() {
        return Err(value_error(format!("needle_probe: {} depths for {} temperatures", depths.len(), temps.len())));
    }
    Ok(tirelab_core::thermal::sensors::needle_probe(&depths, &temps, depth))
}

/// The laser experiment (tirelab_core::characterization) of an
/// ExperimentConfig (JSON): each camera's frames, a (frames, pixels) array
/// of face temperatures, K. Runs without the GIL.
#[pyfunction]
fn laser_experiment<'py>(py: Python<'py>, config_json: &str) -> PyResult<Vec<Bound<'py, PyArray2<f64>>>> {
    use tirelab_core::characterization::{ExperimentConfig, LaserExperiment};
    let cfg = ExperimentConfig::from_json(config_json).map_err(value_error)?;
    let pixels: Vec<usize> = cfg.cameras.iter().map(|c| c.pixels.len()).collect();
    let mut e = LaserExperiment::new(cfg).map_err(value_error)?;
    let frames = py.allow_threads(|| e.run());
    frames
        .into_iter()
        .zip(pixels)
        .map(|(f, n)| {
            let rows = if n == 0 { 0 } else { f.len() / n };
            PyArray1::from_vec(py, f).reshape([rows, n])
        })
        .collect()
}

/// JSON Schema (a JSON text) of every configuration the core reads, keyed by
/// type: ThermalConfig, CoupledConfig, BrushParams, MfParams.
#[pyfunction]
fn config_schema() -> String {
    tirelab_core::contract::schemas().to_string()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ThermalStepper>()?;
    m.add_class::<PyMagicFormula>()?;
    m.add_class::<CoupledStepper>()?;
    m.add_class::<MfStepper>()?;
    m.add_class::<BrushStepper>()?;
    m.add_class::<TireStepper>()?;
    m.add_class::<TirePairStepper>()?;
    m.add_class::<Wheels>()?;
    m.add_class::<BikeStepper>()?;
    m.add("VEHICLE_CHANNELS", tirelab_core::vehicle::bike::VehicleRecord::NAMES.to_vec())?;
    m.add("WORK_NAMES", tirelab_core::vehicle::bike::WORK_NAMES.to_vec())?;
    m.add_function(wrap_pyfunction!(mf_parameter_names, m)?)?;
    m.add_function(wrap_pyfunction!(config_schema, m)?)?;
    m.add_function(wrap_pyfunction!(needle_probe, m)?)?;
    m.add_function(wrap_pyfunction!(laser_experiment, m)?)?;
    m.add("SENSOR_CHANNELS", tirelab_core::thermal::sensors::SENSOR_CHANNELS.to_vec())?;
    m.add("INPUT_CHANNELS", INPUT_CHANNELS.to_vec())?;
    m.add("WHEEL_INPUTS", WheelState::NAMES.to_vec())?;
    m.add("TIRE_OUTPUTS", TireOutput::NAMES.to_vec())?;
    m.add("BRUSH_INPUTS", BrushInput::NAMES.to_vec())?;
    m.add("BRUSH_OUTPUTS", BrushOutput::NAMES.to_vec())?;
    m.add("MF_INPUTS", MfInput::NAMES.to_vec())?;
    m.add("MF_VERTICAL_INPUTS", mf::VERTICAL_FORCE_INPUTS.to_vec())?;
    m.add("MF_OUTPUTS", MfOutput::NAMES.to_vec())?;
    m.add("MF_LIMIT_NAMES", mf::limit::NAMES.to_vec())?;
    m.add("ENERGY_TERMS", Energy::NAMES.to_vec())?;
    m.add("LAYER_NAMES", LAYER_NAMES.to_vec())?;
    m.add("PATCH_OUTPUTS", PATCH_NAMES.to_vec())?;
    m.add("WHEEL_TEMPERATURES", WHEEL_TEMPERATURES.to_vec())?;
    Ok(())
}
