"""Parameter sweeps: grid and seeded random designs over named parameters, evaluated
serially, on a local process pool or on Dask, resumable, written as CSV with JSON metadata.

Example:
    >>> from puma_control.sweeps import Grid, run_sweep
    >>> def square(values, seed):
    ...     return {"square": values["x"] ** 2}
    >>> table = run_sweep(square, Grid({"x": [1.0, 2.0, 3.0]}), progress=False)
    >>> table.column("square").tolist()
    [1.0, 4.0, 9.0]
"""

from puma_control.sweeps.backends import DaskBackend, ProcessPoolBackend, SerialBackend
from puma_control.sweeps.design import Grid, Point
from puma_control.sweeps.random_design import Choice, IntegerRange, LogUniform, RandomDesign, Uniform
from puma_control.sweeps.runner import evaluate_point, run_sweep
from puma_control.sweeps.table import Row, SweepTable

__all__ = [
    "Choice",
    "DaskBackend",
    "Grid",
    "IntegerRange",
    "LogUniform",
    "Point",
    "ProcessPoolBackend",
    "RandomDesign",
    "Row",
    "SerialBackend",
    "SweepTable",
    "Uniform",
    "evaluate_point",
    "run_sweep",
]
