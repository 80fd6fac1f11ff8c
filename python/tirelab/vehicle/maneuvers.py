"""Maneuvers for the ridden motorcycle: a path on the road and a target
speed along it, for the virtual rider to follow (`tirelab.ride`).

A path is sampled every `DS` metres of arc length. Slaloms and lane
changes are built from curvature (arcs and straights, or a smooth offset),
and their target speed from a lateral acceleration limit and the rider's
acceleration and braking limits (forward and backward passes over the
path), the way a rider sets up a line; a steady turn and a straight hold the
speed asked for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from ..errors import ParameterError
from ..units import Quantity, si

#: Arc length between path samples, m.
DS = 0.05
G = 9.81


@dataclass(frozen=True)
class Maneuver:
    """A path (x, y, m, every `ds` of arc length) and the target speed at each point (m/s)."""

    name: str
    x: np.ndarray
    y: np.ndarray
    speed: np.ndarray
    ds: float = DS
    #: Cones (n x 2, m) to draw, if any.
    cones: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    description: str = ""

    @property
    def length(self) -> float:
        return self.ds * (len(self.x) - 1)

    @property
    def heading(self) -> float:
        """At the start, rad."""
        return math.atan2(self.y[1] - self.y[0], self.x[1] - self.x[0])

    def curvature(self) -> np.ndarray:
        """Along the path, 1/m (positive turning left)."""
        dx, dy = np.gradient(self.x, self.ds), np.gradient(self.y, self.ds)
        ddx, ddy = np.gradient(dx, self.ds), np.gradient(dy, self.ds)
        return (dx * ddy - dy * ddx) / np.maximum((dx * dx + dy * dy) ** 1.5, 1e-12)


def _from_curvature(kappa: np.ndarray, ds: float = DS, heading: float = 0.0, start=(0.0, 0.0)):
    """The path whose curvature is `kappa` at each sample (midpoint rule on the heading)."""
    psi = heading + np.concatenate([[0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) * ds)])
    mid = 0.5 * (psi[1:] + psi[:-1])
    x = start[0] + np.concatenate([[0.0], np.cumsum(np.cos(mid) * ds)])
    y = start[1] + np.concatenate([[0.0], np.cumsum(np.sin(mid) * ds)])
    return x, y


def speed_profile(kappa: np.ndarray, top_speed: float, lateral: float, acceleration: float, braking: float,
                  ds: float = DS, start: float | None = None) -> np.ndarray:
    """The fastest speed along a path within the top speed and a g-g
    diagram: the lateral acceleration at most `lateral` (v^2 |kappa|), and
    the acceleration and braking between samples within an ellipse,
    (a_x / a_max)^2 + (a_y / lateral)^2 <= 1, a_max `acceleration` or
    `braking` (m/s^2): the quasi-steady lap of Lot and Biral (2014, "A
    curvilinear abscissa approach for the lap time optimization of racing
    vehicles") and Cossalter's g-g diagram of a motorcycle ("Motorcycle
    Dynamics", 2006), so that a rider does not brake or drive
    hard at full lean. From `start` if given."""
    v = np.minimum(top_speed, np.sqrt(lateral / np.maximum(np.abs(kappa), 1e-9)))
    if start is not None:
        v[0] = min(v[0], start)

    def within(i: int, a_max: float) -> float:
        """The longitudinal acceleration the ellipse leaves at sample i."""
        share = min(1.0, v[i] ** 2 * abs(kappa[i]) / lateral)
        return a_max * math.sqrt(1.0 - share * share)

    for i in range(1, len(v)):
        v[i] = min(v[i], math.sqrt(v[i - 1] ** 2 + 2 * within(i - 1, acceleration) * ds))
    for i in range(len(v) - 2, -1, -1):
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2 * within(i + 1, braking) * ds))
    return v


#: A racer's pace on a lap: the limits of the plan for tires in their window
#: (1.12 g lateral, 0.92 g braking), to ride with the rider's `grip_pace` at
#: 0.5 (`RACER_GAINS`), slower while the tires are cold.
RACE_PACE = {"lateral_acceleration": "11 m/s^2", "braking": "9 m/s^2"}
RACER_GAINS = {"grip_pace": 0.5}


#: The paper's two lines through the slalom differ in the radius with which
#: the rider approaches the cones (path A tighter, B wider): here the radius
#: of the arc around each cone and the clearance at its apex, m (the same
#: clearance for both: the lines differ in radius only).
LINES = {"tight": (8.0, 1.5), "wide": (16.0, 1.5)}


def slalom(*, line: str = "tight", speed: Quantity = "14 m/s", cone_spacing: Quantity = "18 m", cones: int = 10,
           lateral_acceleration: Quantity = "8 m/s^2", acceleration: Quantity = "4 m/s^2",
           braking: Quantity = "6 m/s^2", lead_in: Quantity = "30 m", apex_radius: Quantity | None = None,
           clearance: Quantity | None = None) -> Maneuver:
    """Cones on a straight line, passed left and right in turn. The `line`
    ("tight" or "wide", LINES) sets the radius of the arc around each cone
    and the clearance at its apex (`apex_radius`, `clearance` set them
    directly); straights join the arcs. The target speed: `speed` at most,
    and what the lateral acceleration, acceleration and braking limits allow."""
    if line not in LINES:
        raise ParameterError(f"slalom: line = {line!r}: one of {', '.join(LINES)}")
    r_default, c_default = LINES[line]
    r = si(apex_radius, "m", "apex_radius", positive=True) if apex_radius is not None else r_default
    c = si(clearance, "m", "clearance", positive=True) if clearance is not None else c_default
    s = si(cone_spacing, "m", "cone_spacing", positive=True)
    if not isinstance(cones, int) or cones < 2:
        raise ParameterError(f"slalom: cones = {cones!r}: a slalom needs 2 cones or more")
    v_top = si(speed, "m/s", "speed", positive=True)
    a_y, a_x, b_x = (si(v, "m/s^2", n, positive=True) for v, n in (
        (lateral_acceleration, "lateral_acceleration"), (acceleration, "acceleration"), (braking, "braking")))
    lead = si(lead_in, "m", "lead_in", positive=True)

    # Half the turn between apexes: an arc of theta, a straight of L, an
    # arc of theta; it must cover the spacing and twice the clearance.
    def straight(theta):
        return (s - 2 * r * math.sin(theta)) / math.cos(theta)

    def miss(theta):
        return 2 * r * (1 - math.cos(theta)) + straight(theta) * math.sin(theta) - 2 * c

    top = min(math.asin(min(1.0, s / (2 * r))), 0.5 * math.pi - 1e-6)
    if miss(top) < 0 or straight(top) < -1e-9:
        raise ParameterError(f"slalom: an arc of {r:g} m around each cone cannot pass cones {s:g} m apart "
                             f"{c:g} m off: use a smaller apex_radius or clearance, or a longer cone_spacing")
    theta = brentq(miss, 1e-9, top)
    n_arc, n_straight = max(1, round(r * theta / DS)), max(0, round(straight(theta) / DS))
    k = 1.0 / r
    pieces = [np.zeros(round(lead / DS))]
    for i in range(cones):
        sign = -1.0 if i % 2 == 0 else 1.0  # first cone passed on its left, turning right around it
        arc = np.full(n_arc if i in (0, cones - 1) else 2 * n_arc, sign * k)
        if i == 0:
            pieces.append(arc)
        else:
            pieces += [np.zeros(n_straight), arc]
    pieces.append(np.zeros(round(lead / DS)))
    kappa = np.concatenate(pieces)
    x, y = _from_curvature(kappa, heading=0.0, start=(0.0, c))
    apexes = [round(lead / DS) + (n_straight + 2 * n_arc) * i for i in range(cones)]
    cone_xy = np.column_stack([x[apexes], np.zeros(cones)])
    v = speed_profile(kappa, v_top, a_y, a_x, b_x)
    return Maneuver(f"slalom ({line})", x, y, v, cones=cone_xy,
                    description=f"{cones} cones {s:g} m apart, arcs of {r:g} m, {c:g} m clearance, at most {v_top:g} m/s")


def steady_turn(*, radius: Quantity = "30 m", speed: Quantity = "12 m/s", duration: Quantity = "20 s",
                direction: str = "left", lead_in: Quantity = "30 m") -> Maneuver:
    """A straight lead-in, then a circle of `radius` at constant `speed` for `duration`."""
    r = si(radius, "m", "radius", positive=True)
    v = si(speed, "m/s", "speed", positive=True)
    t = si(duration, "s", "duration", positive=True)
    if direction not in ("left", "right"):
        raise ParameterError(f"steady_turn: direction = {direction!r}: 'left' or 'right'")
    if v * v / r > 1.5 * G:
        raise ParameterError(f"steady_turn: {v:g} m/s on a {r:g} m radius needs {v * v / r / G:.2f} g of lateral "
                             "acceleration, above 1.5 g")
    lead = si(lead_in, "m", "lead_in", positive=True)
    sign = 1.0 if direction == "left" else -1.0
    kappa = np.concatenate([np.zeros(round(lead / DS)), np.full(round((v * t + 20.0) / DS), sign / r)])
    x, y = _from_curvature(kappa)
    return Maneuver(f"steady turn ({direction})", x, y, np.full(len(x), v),
                    description=f"radius {r:g} m at {v:g} m/s")


def straight(*, length: Quantity = "200 m", speed: Quantity = "15 m/s", final_speed: Quantity | None = None,
             acceleration: Quantity = "4 m/s^2", braking: Quantity = "7 m/s^2") -> Maneuver:
    """A straight from `speed` to `final_speed` (accelerating or braking at
    the limits), then holding it."""
    n = round(si(length, "m", "length", positive=True) / DS)
    v0 = si(speed, "m/s", "speed", positive=True)
    v1 = v0 if final_speed is None else si(final_speed, "m/s", "final_speed", positive=True)
    a, b = si(acceleration, "m/s^2", "acceleration", positive=True), si(braking, "m/s^2", "braking", positive=True)
    s = np.arange(n + 1) * DS
    v = np.sqrt(np.maximum(v0 ** 2 + 2 * a * s, 0)) if v1 >= v0 else np.sqrt(np.maximum(v0 ** 2 - 2 * b * s, 0))
    v = np.minimum(v, v1) if v1 >= v0 else np.maximum(v, v1)
    return Maneuver("straight", s, np.zeros(n + 1), v, description=f"{v0:g} to {v1:g} m/s")


def lane_change(*, speed: Quantity = "15 m/s", offset: Quantity = "3.5 m",
                lateral_acceleration: Quantity = "6 m/s^2", change_length: Quantity | None = None) -> Maneuver:
    """An ISO 3888-2-like double lane change at constant speed: 15 m
    entry, a change over to a lane `offset` to the left, 11 m in it, a
    change back, 30 m exit; each change a half cosine (continuous heading),
    whose sharpest curvature is `offset/2 (pi/L)^2`. The changes are ISO's
    13.5 and 12.5 m where the speed takes them within `lateral_acceleration`
    (ISO's geometry is for cars: at 15 m/s its 3.5 m change needs 2.1 g on
    the line), else as long as that limit asks (`L = pi sqrt(offset v^2 / (2
    a))`); `change_length` sets both."""
    v = si(speed, "m/s", "speed", positive=True)
    w = si(offset, "m", "offset", positive=True)
    a = si(lateral_acceleration, "m/s^2", "lateral_acceleration", positive=True)
    if change_length is not None:
        over = back = si(change_length, "m", "change_length", positive=True)
    else:
        least = math.pi * math.sqrt(w * v * v / (2 * a))
        over, back = max(13.5, least), max(12.5, least)
    peak = w / 2 * (math.pi / min(over, back)) ** 2 * v * v
    if peak > 1.5 * G:
        raise ParameterError(f"lane_change: {w:g} m over {min(over, back):g} m at {v:g} m/s needs {peak / G:.2f} g "
                             "of lateral acceleration on the line, above 1.5 g")
    x = np.arange(0.0, 15 + over + 11 + back + 30, DS)
    y = np.zeros_like(x)
    for start, length, sign in ((15.0, over, 1.0), (15 + over + 11, back, -1.0)):
        u = np.clip((x - start) / length, 0, 1)
        y += sign * w * 0.5 * (1 - np.cos(np.pi * u))
    # Resampled at equal arc length.
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    grid = np.arange(0.0, s[-1], DS)
    return Maneuver("lane change", np.interp(grid, s, x), np.interp(grid, s, y), np.full(len(grid), v),
                    description=f"{w:g} m offset over {over:.1f} and {back:.1f} m at {v:g} m/s "
                                f"({peak / G:.2f} g on the line)")


def _read_columns(path, required: dict[str, str], optional: dict[str, str], what: str) -> dict[str, np.ndarray]:
    """The columns of a CSV whose header labels carry units (`x[m]`), in SI;
    every failure a one-line error naming the file, the column and the row."""
    import pandas as pd

    from ..errors import csv_problem, one_line
    from ..units import split_label, to_si

    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"{path}: no such {what} file")
    try:
        df = pd.read_csv(path, comment="#")
    except pd.errors.ParserError as e:
        raise ParameterError(f"{path}: {csv_problem(e)}") from None
    except Exception as e:
        raise ParameterError(f"{path}: cannot read: {one_line(e)}") from None
    labels = {split_label(c)[0]: c for c in df.columns}
    out = {}
    for name, unit in {**required, **optional}.items():
        if name not in labels:
            if name in required:
                raise ParameterError(f"{path}: no column '{name}' (expected {', '.join(f'{n}[{u}]' for n, u in required.items())})")
            continue
        label = labels[name]
        given = split_label(label)[1] or unit
        values = pd.to_numeric(df[label], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if len(bad):
            raise ParameterError(f"{path}: column '{label}', row {bad[0]} (line {bad[0] + 2 + _comment_lines(path)}): "
                                 f"not a finite number: {df[label].iloc[bad[0]]!r}")
        try:
            out[name] = to_si(values, given, unit)
        except ValueError as e:
            raise ParameterError(f"{path}: column '{label}': {e}") from None
    return out


def _comment_lines(path: Path) -> int:
    n = 0
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if not line.startswith("#"):
                break
            n += 1
    return n


def _resample_closed(x: np.ndarray, y: np.ndarray, where: str,
                     width: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """A closed centerline through the points (periodic cubic spline on
    their chord length), sampled every DS; the width at each sample (linear
    between the points), if given."""
    from scipy.interpolate import CubicSpline

    if len(x) < 4:
        raise ParameterError(f"{where}: a track needs 4 centerline points or more, not {len(x)}")
    if math.hypot(x[-1] - x[0], y[-1] - y[0]) < 1e-6:  # given closed: drop the repeat
        x, y = x[:-1], y[:-1]
        width = width[:-1] if width is not None else None
    seg = np.hypot(np.diff(np.append(x, x[0])), np.diff(np.append(y, y[0])))
    if np.any(seg < 1e-6):
        i = int(np.argmin(seg))
        raise ParameterError(f"{where}: points {i} and {(i + 1) % len(x)} coincide")
    u = np.concatenate([[0.0], np.cumsum(seg)])
    sx = CubicSpline(u, np.append(x, x[0]), bc_type="periodic")
    sy = CubicSpline(u, np.append(y, y[0]), bc_type="periodic")
    fine = np.linspace(0.0, u[-1], int(u[-1] / (DS / 4)) + 1)
    fx, fy = sx(fine), sy(fine)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(fx), np.diff(fy)))])
    grid = np.arange(0.0, s[-1], DS)
    w = np.interp(np.interp(grid, s, fine), u, np.append(width, width[0])) if width is not None else None
    return np.interp(grid, s, fx), np.interp(grid, s, fy), w


#: Spacing of the racing line's points, m (docs/validation.md: within 0.2 % of
#: half of it), and the margin it keeps from each edge, m: the virtual rider's
#: path error at speed (up to 2.1 m on the test circuit: its pure pursuit
#: cuts into the bends) and 0.4 m of the bike's half width.
RACING_LINE_SPACING = 3.0
RACING_LINE_MARGIN = 2.5


def racing_line(x: np.ndarray, y: np.ndarray, half_width: np.ndarray,
                spacing: float = RACING_LINE_SPACING) -> tuple[np.ndarray, np.ndarray]:
    """The minimum-curvature closed line within a track (Braghin et al.
    2008, "Race driver model"): points every about `spacing` along the closed
    centerline (x, y), each moved by n_i along its normal within +-half_width,
    minimising the integral of the squared curvature, sum(kappa_i^2 ds_i),
    with kappa_i the curvature of the circle through three consecutive points
    (Menger's: 2 (a x b) / (|a| |b| |a + b|)) and ds_i the mean of the two
    chords. Projected Gauss-Newton (Bertsekas 1982): the offsets at a bound
    whose gradient pushes them out are held there, the others take the
    Gauss-Newton step (ds held), clipped to the bounds and halved until the
    integral falls. kappa_i depends on three neighbours only: its Jacobian
    takes six evaluations (the offsets of every third point moved together).
    Returns the line's points (closed, the first not repeated)."""
    n = 3 * max(2, math.ceil(len(x) * DS / spacing / 3))
    pick = np.linspace(0, len(x), n, endpoint=False).astype(int)
    cx, cy, bound = x[pick], y[pick], np.maximum(half_width[pick], 0.0)
    tx, ty = np.roll(cx, -1) - np.roll(cx, 1), np.roll(cy, -1) - np.roll(cy, 1)
    norm = np.hypot(tx, ty)
    nx, ny = -ty / norm, tx / norm  # to the left

    def curvature(off):
        px, py = cx + off * nx, cy + off * ny
        ax, ay = px - np.roll(px, 1), py - np.roll(py, 1)
        bx, by = np.roll(px, -1) - px, np.roll(py, -1) - py
        la, lb, lc = np.hypot(ax, ay), np.hypot(bx, by), np.hypot(ax + bx, ay + by)
        return 2.0 * (ax * by - ay * bx) / (la * lb * lc), 0.5 * (la + lb)

    def integral(off):
        kappa, ds = curvature(off)
        return float(np.sum(kappa * kappa * ds))

    i, h = np.arange(n), 1e-6
    off = np.zeros(n)
    for _ in range(200):
        kappa, ds = curvature(off)
        jac = np.zeros((n, n))
        for r in range(3):
            e = np.zeros(n)
            e[r::3] = h
            jac[i, (i + (r - i + 1) % 3 - 1) % n] = (curvature(off + e)[0] - curvature(off - e)[0]) / (2 * h)
        grad = jac.T @ (ds * kappa)
        hess = jac.T @ (ds[:, None] * jac)
        held = ((off <= -bound + 1e-9) & (grad > 0)) | ((off >= bound - 1e-9) & (grad < 0))
        free = ~held
        if not free.any() or np.max(np.abs(grad[free])) < 1e-12:
            break
        step = np.zeros(n)
        ridge = 1e-12 * np.trace(hess) / n  # straights: offsets that keep them straight leave kappa alone
        step[free] = np.linalg.solve(hess[np.ix_(free, free)] + ridge * np.eye(free.sum()), -grad[free])
        now, t = integral(off), 1.0
        while t > 1e-6:
            trial = np.clip(off + t * step, -bound, bound)
            if integral(trial) < now:
                break
            t *= 0.5
        else:
            break
        moved = np.max(np.abs(trial - off))
        off = trial
        if moved < 1e-7:
            break
    return cx + off * nx, cy + off * ny


def _track_path(track) -> Path:
    """A shipped track by name (`test_circuit`), or a path."""
    from importlib import resources

    shipped = Path(str(resources.files("tirelab") / "data" / "tracks" / f"{track}.csv"))
    return shipped if isinstance(track, str) and not Path(track).suffix and shipped.is_file() else Path(track)


def lap(track="test_circuit", *, laps: int = 1, line: str | None = None, margin: Quantity = RACING_LINE_MARGIN,
        top_speed: Quantity = "40 m/s", lateral_acceleration: Quantity = "8 m/s^2",
        acceleration: Quantity = "5 m/s^2", braking: Quantity = "7 m/s^2", start_speed: Quantity = "15 m/s") -> Maneuver:
    """Laps of a track: a centerline CSV (`x[m], y[m]`, optional `width[m]`;
    closed: the last point joins the first) or the shipped `test_circuit`.
    The `line`: "racing", the minimum-curvature line within the track less
    `margin` from each edge (`racing_line`; the default when the file gives
    the width), or "centre", the centerline. The speed profile is the
    fastest within the lateral, acceleration and braking limits, from
    `start_speed`."""
    if not isinstance(laps, int) or laps < 1:
        raise ParameterError(f"lap: laps = {laps!r}: 1 or more")
    path = _track_path(track)
    cols = _read_columns(path, {"x": "m", "y": "m"}, {"width": "m"}, "track")
    width = cols.get("width")
    line = line if line is not None else ("racing" if width is not None else "centre")
    if line not in ("racing", "centre"):
        raise ParameterError(f"lap: line = {line!r}: 'racing' or 'centre'")
    if width is not None and np.any(width <= 0):
        row = int(np.flatnonzero(width <= 0)[0])
        raise ParameterError(f"{path}: column 'width', row {row}: {width[row]:g} m, must be positive")
    if line == "racing" and width is None:
        raise ParameterError(f"{path}: the racing line needs the track's width (a width[m] column)")
    x, y, w = _resample_closed(cols["x"], cols["y"], str(path), width)
    if line == "racing":
        half = 0.5 * w - si(margin, "m", "margin")
        x, y, _ = _resample_closed(*racing_line(x, y, half), str(path))
    x, y = np.tile(x, laps), np.tile(y, laps)
    x, y = np.append(x, x[0]), np.append(y, y[0])
    man = Maneuver("lap", x, y, np.zeros(len(x)))
    kappa = man.curvature()
    v = speed_profile(kappa, si(top_speed, "m/s", "top_speed", positive=True),
                      si(lateral_acceleration, "m/s^2", "lateral_acceleration", positive=True),
                      si(acceleration, "m/s^2", "acceleration", positive=True),
                      si(braking, "m/s^2", "braking", positive=True),
                      start=si(start_speed, "m/s", "start_speed", positive=True))
    length = man.length / laps
    return Maneuver(f"{laps} lap{'s' if laps > 1 else ''} of {path.stem}", x, y, v,
                    description=f"{length:.0f} m a lap on the {line} line, {v.min():.1f} to {v.max():.1f} m/s")


def lean_acceleration(lean, crown_radius: float = 0.0, cg_height: float = 1.0):
    """The lateral acceleration (m/s^2, positive left, ISO) that a lean
    (rad, positive right) holds in a steady turn: the resultant of gravity
    and the centripetal force passes through the contact point, which a
    crown of radius rho moves in by rho sin(lean): a_y = -g (h - rho)
    sin(lean) / (rho + (h - rho) cos(lean)), h the centre of mass's height
    upright; rho = 0 is the thin wheel's -g tan(lean). The rider's lean-in
    and the wheels' gyroscopic moment are left out (docs/physics.md)."""
    arm = cg_height - crown_radius
    return -G * arm * np.sin(lean) / (crown_radius + arm * np.cos(lean))


def acceleration_lean(a_y, crown_radius: float = 0.0, cg_height: float = 1.0):
    """The lean that holds `a_y` (`lean_acceleration` inverted): the
    effective lean atan(-a_y / g) plus the crown's asin(rho sin(phi_eff) /
    (h - rho))."""
    eff = np.arctan2(-np.asarray(a_y, dtype=float), G)
    return eff + np.arcsin(np.clip(crown_radius * np.sin(eff) / (cg_height - crown_radius), -1.0, 1.0))


def crown_and_height(bike) -> tuple[float, float]:
    """The mean crown radius of a bike's two tires and the upright height of
    its centre of mass, m (what `lean_acceleration` takes); (0, 1) for no bike."""
    if bike is None:
        return 0.0, 1.0
    crown = 0.5 * sum(bike.tires[end].spec.geometry.crown_radius for end in ("front", "rear"))
    return crown, float(bike.centre_of_mass[1])


def replay(trace, *, lead_in: Quantity = "20 m", bike=None) -> Maneuver:
    """A line and speed that reproduce a measured speed and lean-angle trace
    (a CSV with `t[s]`, `speed[...]`, `lean[...]`, units in the header, or a
    DataFrame of t, speed, lean in SI): the path's curvature is the one that
    lean holds in a steady turn, `k = a_y / v^2` (`lean_acceleration`; lean
    positive to the right turns right), with the crown of the bike's tires
    and its centre of mass when `bike` is given (a `Bike`; the thin wheel's
    g tan(lean) otherwise, 10 % more curvature at 45 deg on Moto3-size
    tires: docs/validation.md), laid out along the distance the speed
    covers; the rider then rides it, leaning as the trace did."""
    import pandas as pd

    if isinstance(trace, pd.DataFrame):
        missing = {"t", "speed", "lean"} - set(trace.columns)
        if missing:
            raise ParameterError(f"replay: the trace needs columns t, speed, lean (missing {', '.join(sorted(missing))})")
        cols = {k: trace[k].to_numpy(dtype=float) for k in ("t", "speed", "lean")}
        where = "replay trace"
    else:
        cols = _read_columns(trace, {"t": "s", "speed": "m/s", "lean": "rad"}, {}, "trace")
        where = str(trace)
    t, v, lean = cols["t"], cols["speed"], cols["lean"]
    if len(t) < 2 or np.any(np.diff(t) <= 0):
        raise ParameterError(f"{where}: t must increase, over 2 rows or more")
    if np.any(v <= 0.5):
        i = int(np.argmax(v <= 0.5))
        raise ParameterError(f"{where}: speed at row {i} is {v[i]:g} m/s: a replay rides at 0.5 m/s or more")
    if np.any(np.abs(lean) >= math.radians(70)):
        i = int(np.argmax(np.abs(lean) >= math.radians(70)))
        raise ParameterError(f"{where}: lean at row {i} is {math.degrees(lean[i]):.0f} deg, beyond 70 deg")
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    lead = si(lead_in, "m", "lead_in", positive=True)
    grid = np.arange(0.0, s[-1] + lead, DS)
    along = np.clip(grid - lead, 0.0, s[-1])
    speed = np.interp(along, s, v)
    kappa = lean_acceleration(np.interp(along, s, lean), *crown_and_height(bike)) / speed ** 2
    kappa[grid < lead] = 0.0
    x, y = _from_curvature(kappa)
    return Maneuver("replay", x, y, speed, description=f"{t[-1] - t[0]:.1f} s of trace, {s[-1]:.0f} m")


#: The GPS path's smoothing, m: the spline may pass this far (rms) from the
#: fixes. What matters is the noise from fix to fix, not the absolute error
#: (a logger GPS's 1-2 m drifts slowly); on a ridden lap with 0.5 m of
#: white noise added, 0.3 m left the noise as curvature (3x the lap's rms
#: curvature) and 0.5 to 1 m did not (docs/validation.md).
GPS_ACCURACY = 0.5


def follow(x, y, speed, *, lead_in: Quantity = "20 m", accuracy: Quantity = GPS_ACCURACY,
           name: str = "GPS path") -> Maneuver:
    """A line through logged positions (x east, y north, m, in time order)
    and the logged speed at each (m/s): smoothing splines of x and y
    against the distance along the fixes, each passing within `accuracy`
    (rms) of them (the fixes' noise would otherwise be curvature: 1 m of
    noise at 1 m spacing is a 1/m swing), sampled every DS, after a straight
    lead-in along the first heading; the speed by distance."""
    from scipy.interpolate import UnivariateSpline

    x, y, v = (np.asarray(a, dtype=float) for a in (x, y, speed))
    if not (len(x) == len(y) == len(v)) or len(x) < 4:
        raise ParameterError(f"{name}: x, y and speed of the same length, 4 points or more (got {len(x)}, {len(y)}, {len(v)})")
    step = np.hypot(np.diff(x), np.diff(y))
    keep = np.concatenate([[True], step > 1e-3])  # a standing bike's repeated fixes
    x, y, v = x[keep], y[keep], v[keep]
    if len(x) < 4:
        raise ParameterError(f"{name}: fewer than 4 distinct positions")
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    sigma = si(accuracy, "m", "accuracy", positive=True)
    sx = UnivariateSpline(s, x, s=len(s) * sigma ** 2)
    sy = UnivariateSpline(s, y, s=len(s) * sigma ** 2)
    fine = np.linspace(0.0, s[-1], max(int(s[-1] / (DS / 4)), 8) + 1)
    fx, fy = sx(fine), sy(fine)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(fx), np.diff(fy)))])
    lead = si(lead_in, "m", "lead_in", positive=True)
    grid = np.arange(0.0, arc[-1], DS)
    px, py = np.interp(grid, arc, fx), np.interp(grid, arc, fy)
    heading = math.atan2(py[1] - py[0], px[1] - px[0])
    back = np.arange(lead, 0.0, -DS)
    px = np.concatenate([px[0] - back * math.cos(heading), px])
    py = np.concatenate([py[0] - back * math.sin(heading), py])
    speed_along = np.interp(np.interp(grid, arc, fine), s, v)
    speed_along = np.concatenate([np.full(len(back), speed_along[0]), speed_along])
    return Maneuver(name, px, py, speed_along, description=f"{arc[-1]:.0f} m of GPS fixes, smoothed to {sigma:g} m")
