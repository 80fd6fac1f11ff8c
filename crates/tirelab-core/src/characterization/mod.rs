//! Thermal characterization from laser heating (the source paper's TRTLab
//! procedure): a laser heats a spot on the tread, cameras watch the tread
//! surface around it and the inner liner behind it, and a 3D Fourier model
//! of the experiment (`experiment`) is fitted to what they saw (in Python,
//! `tirelab.characterization`).

pub mod experiment;

pub use experiment::{Camera, ExperimentConfig, Face, LaserExperiment, LaserProfile, Pixel};
