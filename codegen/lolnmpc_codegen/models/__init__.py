"""The four model declarations of the paper (sections "Standard UAV model",
"Choice of control inputs" and "Proposed LoL-NMPC Methodology")."""

from .lol import lol_model
from .motor_force import motor_force_model
from .motor_speed import motor_speed_model
from .standard import standard_model

ALL_MODELS = (standard_model, lol_model, motor_speed_model, motor_force_model)
"""Every model declaration, in generation order."""
