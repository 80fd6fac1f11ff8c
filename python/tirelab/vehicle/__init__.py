"""The motorcycle: bikes as data (`Bike`), their multibody model on MuJoCo
(`multibody`), the linearized straight-running motion (`eigenvalues`), the
maneuvers (`maneuvers`) and the ride (`ride`: the bike, its rider and both
coupled tires through a maneuver)."""

from . import maneuvers
from .bike import Bike
from .linear import eigenvalues
from .rides import ride

__all__ = ["Bike", "eigenvalues", "maneuvers", "ride"]
