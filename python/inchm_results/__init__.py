"""Read an inchm run folder from Python: snapshots with their times, fields with their units,
history.csv / materials.csv / monitor tables as numpy columns, summary.json and the ledger.

    import sys; sys.path.insert(0, "<repo>/python")     # or run through scripts/python
    from inchm_results import Run
    run = Run("out/sod")
    run.times                                 # snapshot times [us]
    snap = run.at(0.2)                        # the snapshot nearest t = 0.2 us (run.last(), run[k])
    p = snap.field("pressure")                # Field: .values (numpy), .unit ("100 GPa"), .label
    run.history()["total_energy"]             # a Table: columns by name, Table.unit(column)

docs/results.md documents the whole interface, the derived fields and the unit table.
"""

from .fields import DERIVED_FIELDS, Field
from .run import Run, Snapshot, open_run
from .tables import Table, read_table
from .units import UNIT_SYSTEM, column_unit, pretty_unit

__all__ = ["Run", "Snapshot", "open_run", "Field", "DERIVED_FIELDS", "Table", "read_table",
           "UNIT_SYSTEM", "column_unit", "pretty_unit"]
