//! Steps per second of the FMU through its C functions, with no importer
//! around it: `cargo run --release -p tirelab-fmu --example fmu_steps`.
//! The tire of tests/data (rear_180_55_ZR17, 16 ribs, Magic Formula,
//! coupled) on a weave at 30 m/s, at 1 ms communication steps (one
//! mechanics substep each, a thermal step every 100) and at 0.1 s (one
//! thermal step and its 100 mechanics substeps each).

use std::ffi::CString;
use std::time::Instant;
use tirelab_fmu::model::{VR_INPUTS, VR_OUTPUTS};
use tirelab_fmu::*;

fn main() {
    let data = format!("{}/tests/data/", env!("CARGO_MANIFEST_DIR"));
    let dir = CString::new(data.clone()).unwrap();
    let read = |name: &str| std::fs::read_to_string(format!("{data}{name}")).unwrap();
    let token_given = CString::new(token(&read("thermal.json"), &read("coupled.json"))).unwrap();
    for (h, steps) in [(1e-3, 200_000usize), (0.1, 2_000)] {
        let i = unsafe {
            fmi3InstantiateCoSimulation(c"bench".as_ptr(), token_given.as_ptr(), dir.as_ptr(), false, false, false, false,
                                        std::ptr::null(), 0, std::ptr::null_mut(), None, std::ptr::null())
        };
        assert!(!i.is_null());
        unsafe {
            assert_eq!(fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0), OK);
            assert_eq!(fmi3ExitInitializationMode(i), OK);
        }
        let in_vr: Vec<u32> = (0..7).map(|k| VR_INPUTS + k).collect();
        let out_vr: Vec<u32> = (0..35).map(|k| VR_OUTPUTS + k).collect();
        let mut out = vec![0.0; out_vr.len()];
        let start = Instant::now();
        for k in 0..steps {
            let t = k as f64 * h;
            let w = [1200.0 + 300.0 * t.sin(), 30.0, 0.02, 0.01 * (2.0 * t).cos(), 0.6 * (0.5 * t).sin(), 298.0, 315.0];
            let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
            unsafe {
                assert_eq!(fmi3SetFloat64(i, in_vr.as_ptr(), 7, w.as_ptr(), 7), OK);
                assert_eq!(fmi3DoStep(i, t, h, true, &mut a, &mut b, &mut c, &mut last), OK);
                assert_eq!(fmi3GetFloat64(i, out_vr.as_ptr(), out_vr.len(), out.as_mut_ptr(), out.len()), OK);
            }
        }
        let wall = start.elapsed().as_secs_f64();
        let simulated = steps as f64 * h;
        println!("communication step {h:>5} s: {:>9.0} steps/s, {:>8.0} simulated s per wall s ({steps} steps, {wall:.2} s)",
                 steps as f64 / wall, simulated / wall);
        unsafe { fmi3FreeInstance(i) };
    }
}
