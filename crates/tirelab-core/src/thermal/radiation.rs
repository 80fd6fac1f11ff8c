//! Long-wave radiation of the tire's outer surfaces, and how it joins the
//! outside convection in one surface exchange.
//!
//! A grey surface of emissivity e at T_s, seeing the road (view factor F, at
//! T_track) and the surroundings (1 - F, at the air's temperature), loses
//!
//! ```text
//! q = e sigma (T_s^4 - T_r^4),   T_r^4 = F T_track^4 + (1 - F) T_air^4,
//! ```
//!
//! the surroundings taken as black (they are large against the tire). The
//! step linearises it about the tread's mean top-node temperature at the
//! step's start (the skin less its half-cell drop): q = h_r (T_s - T_r), h_r
//! = e sigma (T_s^2 + T_r^2)(T_s + T_r), the secant, exact at that
//! temperature. Convection and radiation then act
//! as one film h_c + h_r towards the weighted sink (h_c T_air + h_r T_r) /
//! (h_c + h_r), which the band's surface condition and the sidewalls' faces
//! take as they took the convection alone (the walls with the secant at
//! their own mean temperature).

use schemars::JsonSchema;
use serde::Deserialize;

/// Stefan-Boltzmann constant, W/(m^2 K^4) (CODATA 2018, exact in the SI).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

/// Radiation of the tread and the sidewalls.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Radiation {
    /// Long-wave emissivity of the rubber, 0..1.
    pub emissivity: f64,
    /// Share of what the surfaces see that is road, 0..1 (the rest: the
    /// surroundings at the air's temperature).
    pub road_view_factor: f64,
}

impl Radiation {
    /// The radiant sink temperature, K.
    pub fn sink(&self, t_track: f64, t_air: f64) -> f64 {
        let f = self.road_view_factor;
        (f * t_track.powi(4) + (1.0 - f) * t_air.powi(4)).powf(0.25)
    }

    /// The linearised coefficient at skin temperature `t_skin` towards the
    /// sink `t_sink`, W/(m^2 K).
    pub fn coefficient(&self, t_skin: f64, t_sink: f64) -> f64 {
        secant(self.emissivity, t_skin, t_sink)
    }
}

/// `e sigma (T_s^2 + T_r^2)(T_s + T_r)`, W/(m^2 K).
fn secant(emissivity: f64, t_skin: f64, t_sink: f64) -> f64 {
    emissivity * STEFAN_BOLTZMANN * (t_skin * t_skin + t_sink * t_sink) * (t_skin + t_sink)
}

/// What the outer surfaces exchange with off the patch during one step:
/// convection to the air (or a warmer's blanket) and radiation.
#[derive(Debug, Clone, Copy, Default)]
pub struct OutsideExchange {
    /// Convective (or blanket) coefficient, W/(m^2 K), and its sink, K.
    pub convective: f64,
    pub t_convective: f64,
    /// Linearised radiative coefficient, W/(m^2 K), and its sink, K.
    pub radiative: f64,
    pub t_radiant: f64,
    /// The emissivity behind `radiative` (0: no radiation), to take the
    /// secant again at another surface's temperature.
    pub emissivity: f64,
}

impl OutsideExchange {
    /// The same exchange for a surface at `t_skin` (its own secant).
    pub fn at(&self, t_skin: f64) -> Self {
        if self.emissivity > 0.0 { Self { radiative: secant(self.emissivity, t_skin, self.t_radiant), ..*self } } else { *self }
    }

    /// The film coefficient of both together, W/(m^2 K).
    pub fn h(&self) -> f64 {
        self.convective + self.radiative
    }

    /// The temperature both together drive the surface towards, K.
    pub fn sink(&self) -> f64 {
        let h = self.h();
        if h > 0.0 { (self.convective * self.t_convective + self.radiative * self.t_radiant) / h } else { self.t_convective }
    }

    /// Splits the heat `flow` (W, into the tire) that the combined film
    /// carried through the exposed `area` (m^2) into its convective and
    /// radiative parts. Over each face h_c (T_c - T_s) = (h_c/h) h (T_sink -
    /// T_s) + h_c h_r (T_c - T_r) / h, whatever the face's T_s, so the split
    /// needs only the sums.
    pub fn split(&self, flow: f64, area: f64) -> (f64, f64) {
        let h = self.h();
        if !(h > 0.0) {
            return (flow, 0.0);
        }
        let exchange = self.convective * self.radiative * (self.t_convective - self.t_radiant) * area;
        let convective = (self.convective * flow + exchange) / h;
        (convective, flow - convective)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The linearised coefficient gives the Stefan-Boltzmann flux exactly at
    /// the skin temperature it was taken at: a black body at 350 K facing
    /// black surroundings at 300 K loses sigma (350^4 - 300^4) = 391.61 W/m^2
    /// (5.670374419e-8 x 6.90625e9); emissivity scales it.
    #[test]
    fn the_secant_coefficient_gives_the_stefan_boltzmann_flux() {
        let black = Radiation { emissivity: 1.0, road_view_factor: 0.0 };
        let q = black.coefficient(350.0, 300.0) * 50.0;
        assert!((q - 391.610233).abs() < 1e-6, "{q}");
        let grey = Radiation { emissivity: 0.93, road_view_factor: 0.0 };
        assert!((grey.coefficient(350.0, 300.0) * 50.0 - 0.93 * q).abs() < 1e-9);
    }

    /// The sink mixes the fourth powers: half road at 320 K and half air at
    /// 290 K radiate as surroundings at (0.5 320^4 + 0.5 290^4)^(1/4) =
    /// 306.10 K, not at the mean 305 K; the ends give the road or the air.
    #[test]
    fn the_radiant_sink_mixes_the_fourth_powers() {
        let r = |f| Radiation { emissivity: 0.9, road_view_factor: f };
        let by_hand = (0.5f64 * 320f64.powi(4) + 0.5 * 290f64.powi(4)).powf(0.25);
        assert!((r(0.5).sink(320.0, 290.0) - by_hand).abs() < 1e-12);
        assert!((by_hand - 306.10103).abs() < 1e-5, "{by_hand}");
        assert!((r(1.0).sink(320.0, 290.0) - 320.0).abs() < 1e-12);
        assert!((r(0.0).sink(320.0, 290.0) - 290.0).abs() < 1e-12);
    }

    /// The combined film and its split: on two faces of 0.3 and 0.7 m^2 at
    /// 340 and 360 K, h_c 40 towards 300 K and h_r 7 towards 280 K, the
    /// combined flow is split into the sums of each law on each face.
    #[test]
    fn the_split_recovers_each_law_face_by_face() {
        let x = OutsideExchange { convective: 40.0, t_convective: 300.0, radiative: 7.0, t_radiant: 280.0, emissivity: 0.0 };
        let faces = [(0.3, 340.0), (0.7, 360.0)];
        let combined: f64 = faces.iter().map(|(a, t)| a * x.h() * (x.sink() - t)).sum();
        let conv: f64 = faces.iter().map(|(a, t)| a * 40.0 * (300.0 - t)).sum();
        let rad: f64 = faces.iter().map(|(a, t)| a * 7.0 * (280.0 - t)).sum();
        let (c, r) = x.split(combined, 1.0);
        assert!((c - conv).abs() < 1e-9 && (r - rad).abs() < 1e-9, "{c} {conv} {r} {rad}");
        // Another surface takes its own secant towards the same sink; without radiation, unchanged.
        let grey = OutsideExchange { radiative: 6.0, emissivity: 0.95, ..x };
        let wall = grey.at(320.0);
        assert!((wall.radiative - 0.95 * STEFAN_BOLTZMANN * (320f64.powi(2) + 280f64.powi(2)) * 600.0).abs() < 1e-12);
        assert_eq!((wall.convective, wall.t_radiant), (40.0, 280.0));
        assert_eq!(x.at(320.0).radiative, 7.0);
        let none = OutsideExchange { t_convective: 300.0, ..Default::default() };
        assert_eq!((none.h(), none.sink(), none.split(0.0, 1.0)), (0.0, 300.0, (0.0, 0.0)));
    }

    /// The split over an exposed area other than 1 m^2: faces of 0.2 and 0.6
    /// m^2 at 340 and 360 K, h_c 40 towards 300 K, h_r 7 towards 280 K. By
    /// hand, convection 0.2 x 40 x (-40) + 0.6 x 40 x (-60) = -1760 W and
    /// radiation 0.2 x 7 x (-60) + 0.6 x 7 x (-80) = -420 W, whose sum -2180 W
    /// the combined film carries through the 0.8 m^2.
    #[test]
    fn the_split_scales_the_exchange_term_with_the_exposed_area() {
        let x = OutsideExchange { convective: 40.0, t_convective: 300.0, radiative: 7.0, t_radiant: 280.0, emissivity: 0.0 };
        let combined: f64 = [(0.2, 340.0), (0.6, 360.0)].iter().map(|(a, t)| a * x.h() * (x.sink() - t)).sum();
        assert!((combined + 2180.0).abs() < 1e-9, "{combined}");
        let (c, r) = x.split(-2180.0, 0.8);
        assert!((c + 1760.0).abs() < 1e-9 && (r + 420.0).abs() < 1e-9, "{c} {r}");
    }
}
