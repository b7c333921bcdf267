"""Your own controller: it runs through the same actuators, faults, measures and verdict as
the built-in laws, and a bad one stops the run with a clear error naming the step."""

import importlib.util
import math

import numpy as np
import pytest

import swarmseg
from conftest import ROOT, scene

spec = importlib.util.spec_from_file_location(
    "santos2014_numpy", ROOT / "python/examples/santos2014_numpy.py"
)
example = importlib.util.module_from_spec(spec)
spec.loader.exec_module(example)


@pytest.mark.parametrize(
    "edits",
    [
        {"steps": 300},
        {"steps": 200, "backend": "rapier"},
        {"steps": 200, "controller.neighbourhood": "local", "controller.c": 3.0},
        {"steps": 200, "robot.max_force": 20.0, "faults.actuator_noise": 0.1},
    ],
)
def test_numpy_santos2014_equals_the_builtin(edits):
    s = scene("santos2014-paper.toml", **edits)
    result = example.compare(s)
    a, b = result["builtin"], result["numpy"]
    assert result["max_position_difference"] == 0.0
    for key in a:
        if key != "wall_s":
            assert a[key] == b[key], key


def test_forces_go_through_the_actuator_limit():
    s = scene("curve-a.toml", steps=20, **{"robot.max_force": 0.25})
    sim = swarmseg.Simulation(s, controller=lambda obs: np.full(obs.positions.shape, 100.0))
    summary = sim.run()
    assert summary["max_applied"] == 0.25
    # Every robot accelerates at 0.25 N / 1 kg along (1, 1) / sqrt 2: speed 0.25 t.
    speed = np.linalg.norm(sim.velocities, axis=1)
    assert np.allclose(speed, 0.25 * 20 * s.dt, rtol=1e-9)


def test_failed_robots_brake_under_a_python_controller():
    s = scene(
        "curve-a.toml",
        steps=60,
        **{"faults.random_failures": 2, "faults.failure_step": 10},
    )
    sim = swarmseg.Simulation(s, controller=lambda obs: np.tile([0.5, 0.0], (len(obs.groups), 1)))
    sim.run()
    speed = np.linalg.norm(sim.velocities, axis=1)
    assert np.sum(speed < 1e-9) == 2, speed
    assert np.sum(np.isclose(speed, 0.5 * 60 * s.dt)) == s.robots - 2


def test_curve_controllers_observe_their_desired_points():
    s = scene("curve-a.toml", steps=5)
    seen = []

    def look(obs):
        seen.append(obs)
        assert obs.desired.shape == obs.positions.shape
        assert obs.indptr.shape == (len(obs.groups) + 1,)
        assert not obs.positions.flags.writeable
        return np.zeros_like(obs.positions)

    swarmseg.Simulation(s, controller=look).run()
    assert [o.step for o in seen] == [1, 2, 3, 4, 5]
    assert seen[2].time == pytest.approx(2 * s.dt)
    # The baseline has none.
    base = scene("santos2014-paper.toml", steps=1)
    swarmseg.Simulation(base, controller=lambda o: seen.append(o.desired) or np.zeros((150, 2))).run()
    assert seen[-1] is None


def test_neighbour_lists_are_the_steps_own_when_read_late():
    # The observation is a copy: one kept past its step and read after the run has moved on
    # gives the lists its controller was handed, as int64 arrays nobody can write to.
    s = scene("curve-a.toml", steps=40)
    seen = []
    # Pulled together, so that the lists change.
    sim = swarmseg.Simulation(s, controller=lambda o: seen.append(o) or -5.0 * o.positions)
    handed = []
    for _ in range(40):
        handed.append(tuple(np.array(a) for a in sim.neighbors()))
        sim.step()
    assert not np.array_equal(handed[0][1], handed[-1][1]), "the lists never changed"
    for obs, (indptr, indices) in zip(seen, handed):
        assert obs.indptr.dtype == np.int64 and not obs.indices.flags.writeable
        assert np.array_equal(obs.indptr, indptr) and np.array_equal(obs.indices, indices)
        assert obs.indices is obs.indices


def _stops(controller, match, tmp_path=None, **edits):
    s = scene("curve-a.toml", steps=20, **edits)
    sim = swarmseg.Simulation(s, controller=controller)
    path = None
    if tmp_path is not None:
        path = tmp_path / "run.rrd"
        sim.save_rerun(str(path))
    with pytest.raises(swarmseg.ControllerError, match=match) as e:
        sim.run()
    assert sim.step_index == e.value.step - 1
    with pytest.raises(swarmseg.SimulationError, match="stopped"):
        sim.step()
    if path is not None:
        assert not path.exists(), "a failed run leaves no recording"
    return e.value


def later(k, value):
    """A controller that is fine until step k, then returns `value` (or raises it)."""

    def f(obs):
        if obs.step < k:
            return np.zeros_like(obs.positions)
        if isinstance(value, Exception):
            raise value
        return value

    return f


def test_bad_returns_stop_the_run_naming_the_step(tmp_path):
    e = _stops(later(4, np.zeros((3, 2))), r"step 4: .*shape \(3, 2\); expected \(13, 2\)")
    assert e.step == 4
    _stops(later(2, np.full((13, 2), math.nan)), r"step 2: .*non-finite force for robot 0")
    _stops(later(3, None), r"step 3: .*shape \(\); expected \(13, 2\)", tmp_path=tmp_path)
    _stops(later(1, "forces"), r"step 1: .*not an array of numbers")
    _stops(later(1, np.zeros((13, 3))), r"shape \(13, 3\)")


def test_exceptions_stop_the_run_with_the_cause(tmp_path):
    e = _stops(later(5, ZeroDivisionError("no")), r"step 5: the controller raised ZeroDivisionError", tmp_path)
    assert isinstance(e.__cause__, ZeroDivisionError)


def test_a_controller_must_be_callable():
    with pytest.raises(TypeError, match="callable"):
        swarmseg.Simulation(scene("curve-a.toml"), controller=3)
