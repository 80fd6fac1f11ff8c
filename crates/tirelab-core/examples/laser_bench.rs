//! Nanoseconds per cell and step of the laser experiment:
//! `cargo run --release -p tirelab-core --example laser_bench`.
use std::time::Instant;
use tirelab_core::characterization::ExperimentConfig;
use tirelab_core::characterization::LaserExperiment;

fn main() {
    let json = r#"{"layers": [{"name": "tread", "thickness": 0.002, "heat_capacity": 2e6, "conductivity": 0.25, "conductivity_ratio": [1.0, 1.0], "cells": 8},
                               {"name": "rest", "thickness": 0.008, "heat_capacity": 2e6, "conductivity": 0.25, "conductivity_ratio": [1.0, 1.0], "cells": 8}],
                   "in_plane_edges": EDGES,
                   "laser": {"power": 0.2, "absorptivity": 0.9, "radius": 0.002, "profile": "gaussian", "on": 0.0, "off": 1e9},
                   "outer": {"convection": 10.0, "emissivity": 0.9, "ambient": 300.0}, "inner": {"convection": 5.0, "emissivity": 0.9, "ambient": 300.0},
                   "initial_temperature": 300.0, "dt": 0.05, "duration": 60.0,
                   "cameras": [{"face": "outer", "pixels": [{"x": 0.0, "y": 0.0}, {"x": 0.002, "y": 0.0}], "times": TIMES}]}"#;
    let times: Vec<String> = (0..=600).map(|f| format!("{}", f as f64 / 10.0)).collect();
    // 24 cells over 12 mm, each 1.095 times the one before
    let w: Vec<f64> = (0..24).map(|i| 1.095f64.powi(i)).collect();
    let total: f64 = w.iter().sum();
    let edges: Vec<String> = (0..=24).map(|i| format!("{}", 0.012 * w[..i].iter().sum::<f64>() / total)).collect();
    let json = json.replace("TIMES", &format!("[{}]", times.join(", "))).replace("EDGES", &format!("[{}]", edges.join(", ")));
    let cfg = ExperimentConfig::from_json(&json).unwrap();
    let mut e = LaserExperiment::new(cfg).unwrap();
    let start = Instant::now();
    let frames = e.run();
    let wall = start.elapsed().as_secs_f64();
    let cells = 24 * 24 * 16;
    let steps = (60.0f64 / 0.05).round();
    println!("{} cells, {steps} steps: {wall:.3} s, {:.1} ns per cell-step; centre {:.2} K at 60 s",
             cells, wall / (cells as f64 * steps) * 1e9, frames[0][frames[0].len() - 2]);
}
