//! The laser experiment against closed forms: the energy it stores, the
//! laser's integral over the cells, the disc's area, and the centre of a
//! Gaussian spot on a semi-infinite solid.

use super::*;

/// Cell edges from 0 to `half`, growing by `growth` from the first.
fn graded(half: f64, n: usize, growth: f64) -> Vec<f64> {
    let total: f64 = (0..n).map(|i| growth.powi(i as i32)).sum();
    let mut e: Vec<f64> = (0..=n).map(|i| half * (0..i).map(|j| growth.powi(j as i32)).sum::<f64>() / total).collect();
    e[n] = half;
    e
}

fn config(layers: Vec<ExperimentLayer>, n: usize, dt: f64, duration: f64) -> ExperimentConfig {
    ExperimentConfig {
        layers,
        in_plane_edges: graded(0.02, n, 1.1),
        laser: Laser { power: 2.0, absorptivity: 0.9, radius: 0.002, profile: LaserProfile::Gaussian, on: 0.0, off: 1e9 },
        outer: FaceExchange { convection: 0.0, emissivity: 0.0, ambient: 300.0 },
        inner: FaceExchange { convection: 0.0, emissivity: 0.0, ambient: 300.0 },
        initial_temperature: 300.0,
        dt,
        duration,
        cameras: vec![Camera { face: Face::Outer, pixels: vec![Pixel { x: 0.0, y: 0.0 }],
                                times: (0..=duration as usize).map(|s| s as f64).collect() }],
    }
}

fn rubber(thickness: f64, cells: usize) -> ExperimentLayer {
    ExperimentLayer { name: "tread".into(), thickness, heat_capacity: 2.0e6, conductivity: 0.25, conductivity_ratio: [1.0, 1.0],
                      cells }
}

#[test]
fn the_cells_get_the_whole_laser_and_the_disc_its_area() {
    let e = LaserExperiment::new(config(vec![rubber(0.01, 4)], 30, 0.1, 1.0)).unwrap();
    // 0.9 of 2 W over the quarter: erf(sqrt(2) 20 mm / 2 mm) is 1 to 1e-40
    assert!((e.quarter_power() - 0.45).abs() < 1e-12);
    let a = 0.003;
    let mut hat = config(vec![rubber(0.01, 4)], 30, 0.1, 1.0);
    hat.laser = Laser { profile: LaserProfile::TopHat, radius: a, ..hat.laser };
    let e = LaserExperiment::new(hat).unwrap();
    assert!((e.quarter_power() - 0.45).abs() < 1e-12, "{}", e.quarter_power());
    // the area of pieces of the disc, by hand: a quarter, a square inside, a strip
    let q = std::f64::consts::PI * a * a / 4.0;
    assert!((disc_area(a, 0.0, 1.0, 0.0, 1.0) - q).abs() < 1e-15);
    assert!((disc_area(a, 0.0, 0.001, 0.0, 0.001) - 1e-6).abs() < 1e-18);
    assert!((disc_area(a, 0.0, a, 0.0, 0.001) - (0.001 * (a * a - 1e-6f64).sqrt() + a * a * (0.001f64 / a).asin()) / 1.0 * 0.5 - 0.0).abs() < 1e-12);
    assert_eq!(disc_area(a, a, 1.0, 0.0, 1.0), 0.0);
}

/// With no exchange at either face the laminate keeps all the laser gave it.
#[test]
fn an_insulated_laminate_stores_what_the_laser_gave() {
    let layers = vec![rubber(0.003, 4),
                      ExperimentLayer { name: "belt".into(), thickness: 0.001, heat_capacity: 3.0e6, conductivity: 2.0,
                                        conductivity_ratio: [4.0, 8.0], cells: 2 },
                      rubber(0.004, 3)];
    let mut cfg = config(layers, 16, 0.05, 3.0);
    cfg.laser.off = 2.0;
    let mut e = LaserExperiment::new(cfg).unwrap();
    e.run();
    let mut stored = 0.0;
    for k in 0..e.nz {
        for j in 0..e.nx {
            for i in 0..e.nx {
                let vol = (e.xe[i + 1] - e.xe[i]) * (e.xe[j + 1] - e.xe[j]) * (e.ze[k + 1] - e.ze[k]);
                stored += e.cap[k] * vol * (e.t[e.idx(i, j, k)] - 300.0);
            }
        }
    }
    assert!((stored - 0.45 * 2.0).abs() < 1e-9 * 0.9, "{stored}");
}

/// The surface at the centre of a Gaussian spot (intensity P/(pi a^2)
/// exp(-r^2/a^2), a = w/sqrt(2)) on a semi-infinite solid rises by
/// P/(pi^(3/2) k a) atan(2 sqrt(kappa t)/a) (Carslaw and Jaeger's point
/// source integrated over the spot). 10 mm of rubber is semi-infinite for
/// 5 s (sqrt(4 kappa t) = 1.6 mm).
#[test]
fn a_gaussian_spot_on_a_thick_slab_heats_its_centre_as_on_a_half_space() {
    let exact = |t: f64| {
        let (p, k, kappa, a) = (1.8, 0.25, 0.25 / 2.0e6, 0.002 / 2f64.sqrt());
        p / (std::f64::consts::PI.powf(1.5) * k * a) * (2.0 * (kappa * t).sqrt() / a).atan()
    };
    let mut errors = vec![];
    // each cell of the first grid halved (the graded in-plane cells too), and the step;
    // the heat stays within 2 mm: fine cells there, coarse ones below
    for (n, growth, cells, dt) in [(12, 1.2f64, 4, 0.1), (24, 1.2f64.sqrt(), 8, 0.05)] {
        let mut cfg = config(vec![rubber(0.002, cells), rubber(0.008, cells)], n, dt, 5.0);
        cfg.in_plane_edges = graded(0.012, n, growth);
        let mut e = LaserExperiment::new(cfg).unwrap();
        let frames = e.run();
        let err = (1..=5).map(|s| (frames[0][s] - 300.0 - exact(s as f64)).abs()).fold(0.0, f64::max);
        errors.push(err / exact(5.0));
    }
    // halving every step: the error falls by 2^p, p near 2 (the Python
    // verification measures the order on finer grids)
    eprintln!("Gaussian centre, max error over the rise: {errors:?}");
    assert!(errors[0] < 0.2 && errors[1] < 0.06, "{errors:?}");
    assert!(errors[1] < errors[0] / 3.0, "second order: {errors:?}");
}

/// The centre of a uniform disc of flux q = P/(pi a^2) on a semi-infinite
/// solid rises by (2 q sqrt(kappa t) / k) (1/sqrt(pi) - ierfc(a / (2
/// sqrt(kappa t)))), ierfc(x) = exp(-x^2)/sqrt(pi) - x erfc(x) (Carslaw and
/// Jaeger, 10.5). The disc's edge crosses cells: their exact area share
/// keeps the absorbed power exact, the edge is smeared by a cell.
#[test]
fn a_uniform_disc_on_a_thick_slab_heats_its_centre_as_on_a_half_space() {
    let (p, k, kappa, a) = (1.8, 0.25, 0.25 / 2.0e6, 0.002);
    let pi = std::f64::consts::PI;
    let ierfc = |x: f64| (-x * x).exp() / pi.sqrt() - x * libm::erfc(x);
    let exact = |t: f64| 2.0 * p / (pi * a * a) * (kappa * t).sqrt() / k * (1.0 / pi.sqrt() - ierfc(a / (2.0 * (kappa * t).sqrt())));
    let mut errors = vec![];
    for (n, growth, cells, dt) in [(12, 1.2f64, 4, 0.1), (24, 1.2f64.sqrt(), 8, 0.05), (48, 1.2f64.powf(0.25), 16, 0.025)] {
        let mut cfg = config(vec![rubber(0.002, cells), rubber(0.008, cells)], n, dt, 5.0);
        cfg.in_plane_edges = graded(0.012, n, growth);
        cfg.laser = Laser { profile: LaserProfile::TopHat, radius: a, ..cfg.laser };
        let frames = LaserExperiment::new(cfg).unwrap().run();
        let err = (1..=5).map(|s| (frames[0][s] - 300.0 - exact(s as f64)).abs()).fold(0.0, f64::max);
        errors.push(err / exact(5.0));
    }
    // measured: 6.3, 1.5 and 0.36 % of the rise, falling by 4.3 and 4.1:
    // second order (the edge's smearing, first order where it is, reaches
    // the centre smoothed by the conduction)
    eprintln!("top-hat centre, max error over the rise: {errors:?}");
    assert!(errors[2] < 0.005, "{errors:?}");
    assert!(errors[1] < errors[0] / 3.0 && errors[2] < errors[1] / 3.0, "second order: {errors:?}");
}
