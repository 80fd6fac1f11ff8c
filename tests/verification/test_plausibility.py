"""Plausibility: the shipped Pre-Moto3 on its Moto3-size slicks
(`pre_moto3_moto3_tires`) on the shipped test circuit for a stint of 8 laps
(about 4 min) at a racer's pace, from cold and from warmers, against the
magnitudes racing tires are published to reach (docs/validation.md,
plausibility). The pace: the lap planned at 11 m/s^2 lateral and 9 m/s^2
of braking (1.12 g and 0.92 g, for tires in their window), ridden at the
square root of the tires' grip factor (`grip_pace` 0.5: slower while they
are cold). The tests assert what the physics gives (signs, orders, bounds
the model must respect); the table of figures beside the published ranges
is printed by

    python tests/verification/test_plausibility.py
"""

from functools import cache

import numpy as np
import tirelab
from tirelab.vehicle import maneuvers as mv
from tirelab.vehicle.bike import Bike

LAPS = 8
C = 273.15
BIKE = "pre_moto3_moto3_tires"
#: A racer's pace (module docstring).
PACE, GAINS = mv.RACE_PACE, mv.RACER_GAINS
#: The bike, the lap's limits and the rider's gains: the racer's stint, and for comparison the
#: 600-class sizes the bike ships on, the default lap, the plan whatever the grip.
SETUPS = {"racer": (BIKE, PACE, GAINS), "base": ("pre_moto3", {}, {})}
#: A needle probe in the tread base, as deep as both shipped treads allow (front 5 mm, rear 6 mm).
PROBE = "4.5 mm"


@cache
def stint(start: str, dp: float = 0.0, laps: int = LAPS, setup: str = "racer"):
    """The ride of `laps` laps from cold (the air's temperature) or from
    warmers (60 min at 80 degC, then 2 min waiting at 25 degC), every cold
    pressure changed by `dp` bar; `setup` one of SETUPS."""
    name, pace, gains = SETUPS[setup]
    bike = Bike.load(name)
    for end in ("front", "rear"):
        tire = bike.tires[end]
        bike.tires[end] = tire.override({"inflation.pressure": f"{tire.spec.inflation.pressure / 1e5 + dp} bar"})
    init = None
    if start == "warm":
        init = {e: tirelab.warm(bike.tires[e], temperature="80 degC", duration="60 min", wait="2 min")
                for e in ("front", "rear")}
    return tirelab.ride(bike, mv.lap(laps=laps, **pace), initial_temperature=init, gains=gains, probe=PROBE)


def straight_drop(channels, window: float = 10.0) -> float:
    """The largest fall of the band-mean tread surface within `window` s, K."""
    t, temp = channels.index.to_numpy(), channels["T_tread_surface"].to_numpy()
    j, drop = 0, 0.0
    for i in range(len(t)):
        while t[j] < t[i] - window:
            j += 1
        drop = max(drop, temp[j:i + 1].max() - temp[i])
    return drop


def window(name: str, end: str) -> str:
    w = Bike.load(name).tires[end].spec.window
    return f"{w.lower - C:.0f}-{w.upper - C:.0f} degC, {w.upper - w.lower:.0f} K wide"


def laps_to_window(r, end: str) -> str:
    """Laps until the tread core reaches the compound window's lower edge."""
    s = r.summary()
    t = s[end]["warm_up_time[s]"]
    return "not in 8 laps" if t is None else f"{t / (s['duration[s]'] / LAPS):.1f} ({t:.0f} s)"


def figures() -> list[tuple[str, str, str, str]]:
    """(row, published range, tirelab on the Moto3 sizes at the racer's
    pace, tirelab on the 600-class sizes on the default lap)."""
    rows = []
    for end in ("front", "rear"):
        def each(f):
            return tuple(f(stint("cold", setup=x), stint("warm", setup=x), SETUPS[x][0]) for x in SETUPS)

        def channels(r):
            return getattr(r, end).channels

        def gain(c, w, _):
            c = channels(c)
            return f"{(c['p_inner_air_gauge'].iloc[-1] - c['p_inner_air_gauge'].iloc[0]) / 1e5:+.3f} bar"

        def pair(name, fmt="{:.1f} / {:.1f} degC", at=-1):
            def f(c, w, _):
                pick = (lambda x: x.max()) if at is None else (lambda x: x.iloc[at])
                return fmt.format(pick(channels(c)[name]) - C, pick(channels(w)[name]) - C)
            return f

        def probe(c, w, _):
            f = lambda r: getattr(r, end).forces["T_probe_centre"].iloc[-1] - C  # noqa: E731
            return f"{f(c):.1f} / {f(w):.1f} degC"

        rows += [
            (f"{end}: gauge pressure gain, 8 laps from cold", "+0.14 to +0.40 bar", *each(gain)),
            (f"{end}: hot pressure, 8 laps from cold / from warmers", "front 1.8-2.4, rear 1.4-2.0 bar",
             *each(lambda c, w, _: f"{channels(c)['p_inner_air_gauge'].iloc[-1] / 1e5:.2f} / "
                                   f"{channels(w)['p_inner_air_gauge'].iloc[-1] / 1e5:.2f} bar")),
            (f"{end}: inner air, 8 laps from cold", "about 40-70 degC",
             *each(lambda c, w, _: f"{channels(c)['T_inner_air'].iloc[-1] - C:.1f} degC")),
            (f"{end}: needle probe at {PROBE} (centre) after the stint, from cold / warmers", "90-130 degC (5-10 mm)",
             *each(probe)),
            (f"{end}: tread core, peak from cold / from warmers", "in the compound's window",
             *each(pair("T_tread_core", at=None))),
            (f"{end}: the compound's window (shipped) and its width", "about 40 K wide",
             *each(lambda c, w, name: window(name, end))),
            (f"{end}: laps to the window, from cold / from warmers", "4-8 / about 1",
             *each(lambda c, w, _: f"{laps_to_window(c, end)} / {laps_to_window(w, end)}")),
            (f"{end}: tread surface, largest fall in 10 s", "15-45 K (derived)",
             *each(lambda c, w, _: f"{straight_drop(channels(c)):.1f} K")),
            (f"{end}: layer order at the end, from cold (surface, core, base, belt)", "core warmest of the tread",
             *each(lambda c, w, _: " / ".join(f"{channels(c)[f'T_{l}'].iloc[-1] - C:.1f}"
                                              for l in ("tread_surface", "tread_core", "tread_base", "belt")))),
            (f"{end}: rim, end from cold / from warmers", "(no published figure)", *each(pair("T_rim"))),
        ]
    return rows


def test_a_stint_from_cold_warms_the_tires_and_their_air():
    """From cold, 8 laps: every layer and the inner air warm, the gauge
    pressure rises by no more than the published upper bound (+0.40 bar;
    measured +0.199 front, +0.177 rear), the inner air stays below the liner,
    and the rim below the inner air (the air's heat sink)."""
    r = stint("cold")
    assert r.crashed is None
    for end in ("front", "rear"):
        c = getattr(r, end).channels
        first, last = c.iloc[0], c.iloc[-1]
        for name in ("T_tread_surface", "T_tread_core", "T_tread_base", "T_belt", "T_plies", "T_inner_liner",
                     "T_inner_air", "T_rim"):
            assert last[name] > first[name] + 0.5, (end, name)
        gain = last["p_inner_air_gauge"] - first["p_inner_air_gauge"]
        assert 0.05e5 < gain < 0.40e5, end
        assert last["T_rim"] < last["T_inner_air"] < last["T_inner_liner"], end


def test_from_warmers_the_tread_warms_into_its_window():
    """From warmers the tread starts near 73 degC (after the 2 min wait)
    and, at the racer's pace, warms into its window: the tread core ends
    warmer than it started and inside the window, some time of the stint
    spent in it (measured: front 76.7 degC against 75, rear 81.8 against
    80), and warmer than the stint from cold."""
    cold, warm = stint("cold"), stint("warm")
    bike = Bike.load(BIKE)
    for end in ("front", "rear"):
        c, w = getattr(cold, end).channels, getattr(warm, end).channels
        core = w["T_tread_core"]
        assert core.iloc[0] > 70 + C
        assert core.iloc[-1] > core.iloc[0] + 1.0, end
        window = bike.tires[end].spec.window
        assert window.lower < core.iloc[-1] < window.upper, (end, core.iloc[-1] - C)
        assert warm.summary()[end]["time_in_window[s]"] > 0
        assert core.iloc[-1] > c["T_tread_core"].iloc[-1]


def test_lower_pressure_runs_hotter_with_a_larger_patch():
    """The pressure lever, 4 laps from cold at the shipped cold pressures
    -0.2, +0 and +0.2 bar: a lower pressure gives a larger patch and more
    rolling loss (Cossalter's f grows as 1/p), so every band layer ends
    warmer (measured rear tread core 50.85 / 49.87 / 49.10 degC, belt 46.45
    / 45.25 / 44.28 degC; front core 49.88 / 48.87 / 48.04); the same lap
    needs the same forces."""
    runs = [stint("cold", dp, laps=4) for dp in (-0.2, 0.0, 0.2)]
    for end in ("front", "rear"):
        last = [getattr(r, end).channels.iloc[-1] for r in runs]
        for name in ("T_tread_core", "T_tread_base", "T_belt", "T_plies"):
            assert last[0][name] > last[1][name] > last[2][name], (end, name, [x[name] for x in last])
        assert last[0]["T_tread_core"] - last[2]["T_tread_core"] > 0.3, end
        areas = [getattr(r, end).channels["patch_area"].mean() for r in runs]
        assert areas[0] > 1.05 * areas[1] > 1.1 * areas[2], (end, areas)


def test_the_magic_formula_feels_the_pressure():
    """At a fixed 4 deg slip angle and 1100 N on the rear, the side force
    follows the .tir's pressure terms (PPY1 = 0.4: the cornering stiffness
    grows with pressure): +-0.2 bar moves |Fy| by more than 1 % each way."""
    from helpers import constant_telemetry

    rear = tirelab.Tire.load("rear_180_55_ZR17")
    tel = constant_telemetry(1.0, Fz=1100.0, vx=20.0, omega=20.0 / 0.3, slip_angle=np.radians(4.0))
    forces = []
    for p in (1.7, 1.9, 2.1):
        tire = rear.override({"inflation.pressure": f"{p} bar"})
        forces.append(abs(tirelab.simulate_tire(tire, tel).forces["Fy"].iloc[-1]))
    assert forces[0] < 0.99 * forces[1] and forces[1] < 0.99 * forces[2], forces


if __name__ == "__main__":
    for row in figures():
        print("| " + " | ".join(row) + " |")
