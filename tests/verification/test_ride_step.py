"""Step convergence of the ride: halving the multibody step (the tires
stepped with it) changes the slalom's mean tire forces and mean speed by
under 1 % (the issue's bound; measured at most 0.48 %; docs/validation.md gives the whole study, 4 to 0.25 ms)."""

import numpy as np

from tirelab.vehicle import maneuvers as mv
from tirelab.vehicle.rides import ride


def means(r):
    return np.array([r.rear.forces["Fx"].abs().mean(), r.rear.forces["Fy"].abs().mean(),
                     r.front.forces["Fx"].abs().mean(), r.front.forces["Fy"].abs().mean(), r.vehicle["speed"].mean()])


def test_halving_the_step_changes_the_slalom_by_under_one_percent():
    man = mv.slalom(line="tight", cones=8)
    coarse, fine = (means(ride("pre_moto3", man, dt=dt)) for dt in ("1 ms", "0.5 ms"))
    assert np.abs(fine / coarse - 1).max() < 0.01, fine / coarse - 1
