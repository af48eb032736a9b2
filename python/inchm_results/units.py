"""Units of what a run writes. The solver's unit system is cm-g-us: length cm, mass g, time us,
so velocity cm/us (10 km/s), pressure and stress g/(cm us^2) = 100 GPa (1 Mbar), energy
g cm^2/us^2 = 1e5 J, specific energy cm^2/us^2 = 1e8 J/kg.

Snapshot datasets carry their unit as the HDF5 attribute "unit" (read from there, not from here).
The CSV tables do not: history.csv and materials.csv columns are listed below (they follow the
solver's README "Output folder"); monitor tables name the unit in the column (time_us, mass_g,
x_cm, u_km_s).
"""

from __future__ import annotations

import re

#: The unit system a snapshot's "unit_system" attribute names.
UNIT_SYSTEM = "cm-g-us"

#: history.csv / materials.csv columns that are not in the suffix rule below.
_COLUMN_UNITS = {
    "step": "1", "time": "us", "dt": "us", "mass": "g",
    "momentum_x": "g cm/us", "momentum_y": "g cm/us",
    "kinetic_energy": "g cm^2/us^2", "internal_energy": "g cm^2/us^2", "total_energy": "g cm^2/us^2",
    "energy_imbalance": "g cm^2/us^2", "particles": "1", "material": "",
    "x_min": "cm", "x_max": "cm", "y_min": "cm", "y_max": "cm",
    # ledger terms
    "boundary_work": "g cm^2/us^2", "boundary_impulse_x": "g cm/us", "boundary_impulse_y": "g cm/us",
    "boundary_impulse_magnitude": "g cm/us", "friction_work": "g cm^2/us^2", "outflow_mass": "g",
    "outflow_momentum_x": "g cm/us", "outflow_momentum_y": "g cm/us", "outflow_energy": "g cm^2/us^2",
    "smoothing_dissipation": "g cm^2/us^2", "smoothing_to_ledger": "g cm^2/us^2", "transfer_mismatch": "g cm^2/us^2",
    "energy_floor_added": "g cm^2/us^2", "energy_floor_count": "1", "body_force_work": "g cm^2/us^2",
    "body_force_impulse_x": "g cm/us", "body_force_impulse_y": "g cm/us", "contact_work": "g cm^2/us^2",
    "contact_heat": "g cm^2/us^2", "contact_impulse_residual": "g cm/us", "fracture_failures": "1",
    "fracture_shear_release": "g cm^2/us^2", "separation_fragments": "1", "separation_shared": "1",
    "separation_searches": "1",
    # rod_impact monitor (rod_history.csv)
    "momentum_to_wall": "g cm/us",
    # fragments.csv
    "fragment": "1", "failed": "1", "dust": "1", "arrest_condition": "1",
}

#: Unit suffixes of monitor columns (longest first).
_SUFFIX_UNITS = [("_km_s", "km/s"), ("_m_s", "m/s"), ("_us", "us"), ("_cm", "cm"), ("_g", "g")]


def column_unit(name: str) -> str:
    """The unit of a CSV column: from the table above, else from its suffix ("x_cm" -> "cm");
    "" when unknown."""
    if name in _COLUMN_UNITS:
        return _COLUMN_UNITS[name]
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return unit
    return ""


def pretty_unit(unit: str) -> str:
    """A unit as a plot label shows it: "us" -> "µs", "cm^3" -> "cm³", "1" -> "" (none)."""
    if unit in ("1", ""):
        return ""
    out = re.sub(r"\bus\b", "µs", unit)
    return out.replace("^2", "²").replace("^3", "³").replace("^-1", "⁻¹")
