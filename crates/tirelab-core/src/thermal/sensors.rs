//! What sensors see: the tread surface an infrared sensor reads, with the
//! flash of the contact that the grid does not resolve; a needle probe in
//! the tread; and the three positions across the tread teams log them at.
//!
//! The contact lasts t_c = chord / v (a few ms), whose thermal penetration
//! sqrt(alpha t_c) (about 20 um) no cell resolves: the grid carries the
//! revolution's mean, and the flash of each passage is added analytically.
//! At the Peclet numbers of a rolling tire (v L / alpha about 1e7) the tread
//! under a uniform flux q is a semi-infinite solid heated through its
//! surface for t_c and left to itself after (Jaeger's moving band source in
//! its high-speed limit, Carslaw and Jaeger, Conduction of Heat in Solids,
//! 1959, chapter 10): a spot a time t_s after the trailing edge is above
//! the skin by
//!
//! ```text
//! dT = 2 q / (e sqrt(pi)) (sqrt(t_c + t_s) - sqrt(t_s)),   e = sqrt(k rho c).
//! ```

use std::f64::consts::PI;

use schemars::JsonSchema;
use serde::Deserialize;

/// An infrared sensor looking at the tread.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InfraredSensor {
    /// Angle of the sensor's spot behind the patch's trailing edge, in the
    /// direction of rotation, rad.
    pub angle: f64,
}

/// A needle probe pushed into the tread (the pit check).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NeedleProbe {
    /// Depth of its tip below the tread surface, m.
    pub depth: f64,
}

/// Names of the sensor channels, infrared then probe, each at the middle
/// of the tread's left, centre and right thirds; a record holds those of
/// the sensors configured.
pub const SENSOR_CHANNELS: [&str; 6] =
    ["T_ir_left", "T_ir_centre", "T_ir_right", "T_probe_left", "T_probe_centre", "T_probe_right"];

/// Linear interpolation of a rib field at each of the three positions
/// (the middle of each third of a tread `width` wide, y positive to the
/// left), from the ribs' `centres`: (rib below, rib above, weight of the
/// one above), held at the outermost ribs' values beyond their centres.
pub fn position_weights(centres: &[f64], width: f64) -> [(usize, usize, f64); 3] {
    let mut order: Vec<usize> = (0..centres.len()).collect();
    order.sort_by(|a, b| centres[*a].total_cmp(&centres[*b]));
    let at = |y: f64| {
        let (first, last) = (order[0], order[order.len() - 1]);
        if y <= centres[first] {
            return (first, first, 0.0);
        }
        if y >= centres[last] {
            return (last, last, 0.0);
        }
        let i = order.windows(2).position(|w| y <= centres[w[1]]).unwrap_or(order.len() - 2);
        let (a, b) = (order[i], order[i + 1]);
        (a, b, (y - centres[a]) / (centres[b] - centres[a]))
    };
    let third = width / 3.0;
    [at(third), at(0.0), at(-third)]
}

/// What a needle probe reads at `depth` below the surface of a profile of
/// node-centre `depths` (ascending) and `temps`, K: linear between the node
/// centres around it, and from the two nearest above the first centre or
/// below the last.
pub fn needle_probe(depths: &[f64], temps: &[f64], depth: f64) -> f64 {
    let (i, w) = probe_weights(depths, depth);
    (1.0 - w) * temps[i] + w * temps[(i + 1).min(temps.len() - 1)]
}

/// The node above the probe's tip and the weight of the one below it, as
/// `needle_probe` takes them (a single node: itself).
pub fn probe_weights(depths: &[f64], depth: f64) -> (usize, f64) {
    if depths.len() < 2 {
        return (0, 0.0);
    }
    let i = depths.partition_point(|d| *d < depth).saturating_sub(1).min(depths.len() - 2);
    (i, (depth - depths[i]) / (depths[i + 1] - depths[i]))
}

/// The flash of one passage through the patch, K: flux `q` (W/m^2) for
/// `contact_time`, read `delay` s after the trailing edge, on rubber of
/// effusivity `effusivity` (J/(m^2 K s^0.5)).
pub fn flash(q: f64, contact_time: f64, delay: f64, effusivity: f64) -> f64 {
    if !(q > 0.0 && contact_time > 0.0) {
        return 0.0;
    }
    2.0 * q / (effusivity * PI.sqrt()) * ((contact_time + delay).sqrt() - delay.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear profile is read exactly anywhere, above the first centre
    /// too; between centres the reading is the chord.
    #[test]
    fn the_probe_reads_the_profile_between_node_centres() {
        let depths = [0.5e-3, 1.5e-3, 3.0e-3, 5.0e-3];
        let linear: Vec<f64> = depths.iter().map(|d| 300.0 + 4000.0 * d).collect();
        for d in [0.0, 0.2e-3, 1.0e-3, 2.9e-3, 4.0e-3, 5.0e-3] {
            assert!((needle_probe(&depths, &linear, d) - (300.0 + 4000.0 * d)).abs() < 1e-12, "{d}");
        }
        let temps = [310.0, 320.0, 330.0, 340.0];
        assert!((needle_probe(&depths, &temps, 2.25e-3) - 325.0).abs() < 1e-12);
        assert!((needle_probe(&depths, &temps, 1.5e-3) - 320.0).abs() < 1e-12);
        assert_eq!(needle_probe(&[1e-3], &[315.0], 3e-3), 315.0);
    }

    /// Four equal ribs of a 120 mm tread have centres at 45, 15, -15, -45
    /// mm: the left third's middle (40 mm) is 25/30 of the way from the rib
    /// at 15 to the rib at 45, the centre halfway between the middle two,
    /// the right mirrors the left; one rib gives itself everywhere.
    #[test]
    fn the_three_positions_interpolate_between_rib_centres() {
        let w = position_weights(&[0.045, 0.015, -0.015, -0.045], 0.12);
        let close = |a: (usize, usize, f64), b: (usize, usize, f64)| (a.0, a.1) == (b.0, b.1) && (a.2 - b.2).abs() < 1e-12;
        assert!(close(w[0], (1, 0, 25.0 / 30.0)), "{:?}", w[0]);
        assert!(close(w[1], (2, 1, 0.5)), "{:?}", w[1]);
        assert!(close(w[2], (3, 2, 5.0 / 30.0)), "{:?}", w[2]);
        assert_eq!(position_weights(&[0.0], 0.12), [(0, 0, 0.0); 3]);
        // Outermost ribs narrower than a third: held at their values.
        let w = position_weights(&[0.01, -0.01], 0.12);
        assert_eq!((w[0].0, w[0].2, w[2].0, w[2].2), (0, 0.0, 1, 0.0));
    }

    /// At the trailing edge (t_s = 0) the flash is Jaeger's high-speed peak
    /// 2 q sqrt(t_c) / (e sqrt(pi)) (Carslaw and Jaeger, chapter 10); long after it
    /// decays as q t_c / (e sqrt(pi t_s)), the heat q t_c of the passage
    /// spread into the depth; no flux or no contact, no flash.
    #[test]
    fn the_flash_peaks_at_the_trailing_edge_and_decays_as_the_root_of_time() {
        let (q, tc, e) = (2e5, 3e-3, 754.0);
        let peak = flash(q, tc, 0.0, e);
        assert!((peak - 2.0 * q * tc.sqrt() / (e * PI.sqrt())).abs() < 1e-12 * peak);
        let late = flash(q, tc, 10.0, e);
        let far = q * tc / (e * (PI * 10.0).sqrt());
        assert!((late - far).abs() < 2e-4 * far, "{late} vs {far}");
        assert!(flash(q, tc, 0.01, e) < peak);
        assert_eq!((flash(0.0, tc, 0.0, e), flash(q, 0.0, 0.0, e)), (0.0, 0.0));
    }

    /// Beyond the node centres the probe extrapolates from the two nearest,
    /// whatever the number of nodes: of centres at 0.5, 1.5, 3, 5 and 7.5
    /// mm at 310, 320, 330, 340 and 345 K, a tip at 10 mm reads 345 + 5 x
    /// 2.5 / 2.5 = 350 K and one at the surface 310 - 10 x 0.5 / 1 = 305 K;
    /// two nodes at 1 and 3 mm, 310 and 330 K, give 320 K at 2 mm, 300 K at
    /// the surface and 340 K at 4 mm.
    #[test]
    fn the_probe_extrapolates_from_the_two_nearest_centres() {
        let depths = [0.5e-3, 1.5e-3, 3.0e-3, 5.0e-3, 7.5e-3];
        let temps = [310.0, 320.0, 330.0, 340.0, 345.0];
        assert!((needle_probe(&depths, &temps, 10e-3) - 350.0).abs() < 1e-9);
        assert!((needle_probe(&depths, &temps, 0.0) - 305.0).abs() < 1e-9);
        assert_eq!(probe_weights(&depths, 10e-3).0, 3);
        let (d2, t2) = ([1e-3, 3e-3], [310.0, 330.0]);
        for (d, t) in [(2e-3, 320.0), (0.0, 300.0), (4e-3, 340.0)] {
            assert!((needle_probe(&d2, &t2, d) - t).abs() < 1e-9, "{d}: {}", needle_probe(&d2, &t2, d));
        }
    }

    /// A flux out of the rubber (q < 0) is no passage's heating: no flash.
    #[test]
    fn no_flash_without_heating() {
        assert_eq!(flash(-2e5, 3e-3, 0.0, 754.0), 0.0);
        assert_eq!(flash(-2e5, 3e-3, 0.01, 754.0), 0.0);
    }
}
