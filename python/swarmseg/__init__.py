"""swarmseg: segregation of heterogeneous robot swarms in curves, on rigid-body physics.

The classes come from the native module (Rust, through pyo3)::

    import swarmseg
    scene = swarmseg.Scene.load("scenes/curve-a.toml").edit({"robot.max_force": 0.3})
    sim = swarmseg.Simulation(scene)
    sim.step(100)
    sim.positions            # N x D, read-only NumPy array
    summary = sim.run()      # the same fields as `swarmseg run --json`

Your own controller: ``Simulation(scene, controller=f)`` with ``f(obs) -> forces (N x D)``,
called once per control step with an :class:`Observation`. The PettingZoo environment is
:class:`swarmseg.env.SegregationEnv`. The reference is docs/python.md.
"""

from __future__ import annotations

import csv as _csv
import os as _os
from typing import Any, Dict, List, Optional, Union

from ._native import (
    ControllerError,
    Observation,
    Scene,
    SceneError,
    Simulation,
    SimulationError,
)
from ._native import run_cli as _run_cli

__all__ = [
    "ControllerError",
    "Observation",
    "Scene",
    "SceneError",
    "Simulation",
    "SimulationError",
    "cli",
    "sweep",
]

__version__ = "0.1.0"

PathLike = Union[str, "_os.PathLike[str]"]


def cli(*args: str) -> tuple:
    """Runs the ``swarmseg`` command line in this process (``cli("run", "scene.toml",
    "--json")``): returns ``(exit_code, stdout, stderr)``. It is the command's own code, so
    a Python-only install has every command without the binary."""
    return _run_cli([str(a) for a in args])


def _number(text: str) -> Any:
    """A runs.csv cell as Python reads it without pandas: bool, int, float, None or str."""
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def sweep(path: PathLike, out: PathLike, *, shard: Optional[str] = None) -> Any:
    """Runs the sweep file ``path`` (as ``swarmseg sweep PATH --out OUT``: every file the
    command writes lands in ``out``) and returns its runs, one row per run: a pandas
    DataFrame when pandas is installed, else a list of dicts.

    ``shard="K/N"`` runs only the K-th of N disjoint slices. A bad sweep raises
    :class:`SceneError` with the command's exit-2 text; a failed run :class:`SimulationError`.
    """
    args = ["sweep", _os.fspath(path), "--out", _os.fspath(out)]
    if shard is not None:
        args += ["--shard", shard]
    code, _, err = _run_cli(args)
    text = err.strip()
    if text.startswith("error: "):
        text = text[len("error: ") :]
    if code == 2:
        e = SceneError(text)
        e.key = None
        e.message = text
        raise e
    if code != 0:
        raise SimulationError(text)
    runs = _os.path.join(_os.fspath(out), "runs.csv")
    try:
        import pandas
    except ImportError:
        with open(runs, newline="") as f:
            rows: List[Dict[str, Any]] = [
                {k: _number(v) for k, v in row.items()} for row in _csv.DictReader(f)
            ]
        return rows
    return pandas.read_csv(runs)
