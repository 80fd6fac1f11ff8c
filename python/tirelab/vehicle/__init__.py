"""The motorcycle: bikes as data (`Bike`), their multibody model on MuJoCo
(`multibody`), and the linearized straight-running motion (`eigenvalues`)."""

from .bike import Bike
from .linear import eigenvalues

__all__ = ["Bike", "eigenvalues"]
