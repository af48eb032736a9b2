"""A field read from a snapshot, with its unit, and the fields derived from stored ones."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List

import numpy as np

from .units import pretty_unit


@dataclass
class Field:
    """One particle field: ``values`` (N, or N x components), ``unit`` (as stored: "100 GPa",
    "cm/us", "1" for dimensionless), ``components`` (names, e.g. ["x", "y"]; [] for a scalar)."""

    name: str
    values: np.ndarray
    unit: str
    components: List[str] = field(default_factory=list)
    derived: bool = False

    @property
    def label(self) -> str:
        """For an axis or colour bar: "pressure [100 GPa]", "plastic_strain" (no unit)."""
        unit = pretty_unit(self.unit)
        return f"{self.name} [{unit}]" if unit else self.name


#: Component names of the stored multi-component fields (as fields.xdmf states them).
COMPONENTS: Dict[int, List[str]] = {2: ["x", "y"], 3: ["xx", "yy", "xy"]}


def _von_mises(a):
    s = a["stress_deviator"]
    tt = a["stress_deviator_tt"] if "stress_deviator_tt" in a else -(s[:, 0] + s[:, 1])
    return np.sqrt(1.5 * (s[:, 0] ** 2 + s[:, 1] ** 2 + tt ** 2 + 2.0 * s[:, 2] ** 2))


#: name -> (stored fields it needs, function of a dict of stored arrays, unit or the field to
#: take it from, doc).
DERIVED_FIELDS: Dict[str, tuple] = {
    "x": (["position"], lambda a: a["position"][:, 0], "position", "x coordinate (axisymmetric: axial)"),
    "y": (["position"], lambda a: a["position"][:, 1], "position", "y coordinate (axisymmetric: radius)"),
    "velocity_x": (["velocity"], lambda a: a["velocity"][:, 0], "velocity", "x velocity"),
    "velocity_y": (["velocity"], lambda a: a["velocity"][:, 1], "velocity", "y velocity"),
    "velocity_magnitude": (["velocity"], lambda a: np.hypot(a["velocity"][:, 0], a["velocity"][:, 1]),
                           "velocity", "speed |v|"),
    "stress_deviator_xx": (["stress_deviator"], lambda a: a["stress_deviator"][:, 0], "stress_deviator", "S_xx"),
    "stress_deviator_yy": (["stress_deviator"], lambda a: a["stress_deviator"][:, 1], "stress_deviator", "S_yy"),
    "stress_deviator_xy": (["stress_deviator"], lambda a: a["stress_deviator"][:, 2], "stress_deviator", "S_xy"),
    "von_mises_stress": (["stress_deviator"], _von_mises, "stress_deviator",
                         "sqrt(3/2 S:S) with S_tt (planar: S_zz = -(S_xx + S_yy) if not stored)"),
    "domain_half_width_x": (["domain_half_width"], lambda a: a["domain_half_width"][:, 0], "domain_half_width",
                            "half width of the particle's domain along x"),
    "domain_half_width_y": (["domain_half_width"], lambda a: a["domain_half_width"][:, 1], "domain_half_width",
                            "half width of the particle's domain along y"),
}
