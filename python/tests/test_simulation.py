"""Simulation from Python: its summary is the CLI's, its arrays are the state, its scenes the
CLI's scenes (errors included)."""

import importlib.machinery
import importlib.util
import json

import numpy as np
import pytest

import swarmseg
from conftest import ROOT, SCENES, scene

# Short runs of shipped scenes covering both backends, both dimensions, unicycles with an
# arena, faults and the baseline controller.
CASES = [
    ("curve-a.toml", {"steps": 400}),
    ("curve-a.toml", {"steps": 300, "backend": "rapier", "robot.max_force": 0.3}),
    ("robotarium.toml", {"steps": 200}),
    ("robotarium.toml", {"steps": 150, "backend": "rapier"}),
    ("helicoid-3d.toml", {"steps": 200}),
    ("santos2014-paper.toml", {"steps": 100}),
    ("curve-b.toml", {"steps": 200, "faults.message_loss": 0.2, "faults.position_noise": 0.01}),
]


@pytest.mark.parametrize("name,edits", CASES)
def test_run_summary_equals_the_cli_json(tmp_path, name, edits):
    s = scene(name, **edits)
    path = tmp_path / "scene.toml"
    path.write_text(s.to_toml())
    code, out, err = swarmseg.cli("run", str(path), "--json")
    assert code == 0, err
    cli = json.loads(out)
    py = swarmseg.Simulation(s).run()
    assert set(py) == set(cli)
    for key in cli:
        if key != "wall_s":
            assert py[key] == cli[key], key
    assert py["steps"] == edits["steps"]


def test_stepping_in_pieces_is_one_run():
    s = scene("curve-a.toml", steps=300)
    whole = swarmseg.Simulation(s)
    whole.step(300)
    pieces = swarmseg.Simulation(s)
    done = sum(pieces.step(n) for n in (1, 49, 100, 150))
    assert done == 300 and pieces.done and pieces.step_index == 300
    assert pieces.step(10) == 0  # past the end: nothing more
    assert np.array_equal(whole.positions, pieces.positions)
    assert np.array_equal(whole.velocities, pieces.velocities)
    assert pieces.time == pytest.approx(300 * s.dt)


def test_arrays_are_read_only_snapshots_of_the_state():
    s = scene("curve-a.toml", steps=50)
    sim = swarmseg.Simulation(s)
    before = sim.positions
    assert before.shape == (s.robots, 2) and before.dtype == np.float64
    for arr in (before, sim.velocities, sim.groups, sim.ranks, sim.b):
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0] = 0
    sim.step(20)
    assert not np.array_equal(before, sim.positions), "the robots moved"
    assert np.array_equal(before, swarmseg.Simulation(s).positions), "an old read stays"
    assert list(sim.groups) == [g for g, n in enumerate(s.group_sizes) for _ in range(n)]
    assert sim.headings is None
    uni = swarmseg.Simulation(scene("robotarium.toml", steps=5))
    assert uni.headings.shape == (uni.scene.robots,)


def test_positions_follow_the_physics_of_a_known_force():
    # The ideal backend's semi-implicit Euler (docs/semantics.md §1: v += a h, then q += v h)
    # from rest under a constant force F on mass m: after k steps v = a k dt and
    # q = q0 + a dt² k (k + 1) / 2, a = F / m. Independent of any controller code.
    s = scene("curve-a.toml", steps=40)
    force = np.tile([0.2, -0.1], (s.robots, 1))
    seen = []

    def push(obs):
        seen.append((obs.step, obs.positions.copy()))
        return force

    sim = swarmseg.Simulation(s, controller=push)
    q0 = sim.positions
    sim.step(40)
    k, a = 40, force / s.mass
    assert np.allclose(sim.positions, q0 + a * s.dt**2 * k * (k + 1) / 2, atol=1e-12)
    assert np.allclose(sim.velocities, a * k * s.dt, atol=1e-12)
    # The controller saw each step's start: step k sees the positions after k − 1 steps.
    assert [k for k, _ in seen] == list(range(1, 41))
    assert np.array_equal(seen[0][1], q0)


def test_measures_agree_with_the_summary():
    s = scene("curve-a.toml", steps=3000)
    sim = swarmseg.Simulation(s)
    summary = sim.run()
    m = sim.measures()
    assert m["segregation_error"] == pytest.approx(summary["segregation_error"], abs=1e-12)
    assert m["mixed_pairs"] == summary["mixed_pairs"]
    assert m["cohesive"] == summary["cohesive"]
    assert m["segregated"] == summary["segregated"]


def test_neighbors_are_the_pairs_within_c():
    s = scene("curve-a.toml", steps=10)
    sim = swarmseg.Simulation(s)
    sim.step(10)
    indptr, indices = sim.neighbors()
    q = sim.positions
    d = np.linalg.norm(q[:, None] - q[None], axis=2)
    for i in range(s.robots):
        want = [j for j in range(s.robots) if j != i and d[i, j] <= s.c]
        assert list(indices[indptr[i] : indptr[i + 1]]) == want


def test_scene_edit_seed_and_round_trip():
    s = swarmseg.Scene.load(SCENES / "curve-a.toml")
    e = s.edit({"robot.max_force": 0.3, "groups.sizes": [5, 5, 5], "backend": "rapier"})
    assert (e.max_force, e.group_sizes, e.backend, e.robots) == (0.3, [5, 5, 5], "rapier", 15)
    assert swarmseg.Scene.from_toml(e.to_toml()) == e
    r = s.with_seed(99)
    assert r.seed == 99 and r != s
    assert not np.array_equal(swarmseg.Simulation(r).positions, swarmseg.Simulation(s).positions)
    assert s.max_force is None, "edits make new scenes"


CURVE_A = (SCENES / "curve-a.toml").read_text()


@pytest.mark.parametrize(
    "old,new,key",
    [
        ("dim = 2", "dim = 4", "dim"),
        ("sizes = [4, 6, 3]", "sizes = [3, 0, 2]", "groups.sizes[1]"),
        ("[robot]", "[robot]\nmax_force = -1.0", "robot.max_force"),
        ("steps = 20000", "steps = [", None),
    ],
)
def test_bad_scenes_raise_the_cli_error(tmp_path, old, new, key):
    assert old in CURVE_A
    path = tmp_path / "bad.toml"
    path.write_text(CURVE_A.replace(old, new, 1))
    with pytest.raises(swarmseg.SceneError) as e:
        swarmseg.Scene.load(path)
    assert e.value.key == key
    assert e.value.message.strip() in str(e.value)
    code, _, err = swarmseg.cli("run", str(path))
    assert code == 2 and err.strip() == f"error: {e.value}"
    with pytest.raises(swarmseg.SceneError) as t:
        swarmseg.Scene.from_toml(path.read_text())
    assert t.value.key == key


def test_bad_edits_and_files_raise_scene_errors(tmp_path):
    s = swarmseg.Scene.load(SCENES / "curve-a.toml")
    with pytest.raises(swarmseg.SceneError) as e:
        s.edit({"robot.max_force": 0.0})
    assert e.value.key == "robot.max_force"
    with pytest.raises(swarmseg.SceneError) as e:
        s.edit({"robot.wings": 2})
    assert e.value.key == "robot.wings" and "unknown field" in e.value.message
    with pytest.raises(swarmseg.SceneError) as e:
        s.edit({"controller.c": "far"})
    assert e.value.key == "controller.c"
    with pytest.raises(TypeError):
        s.edit({"robot.max_force": object()})
    with pytest.raises(swarmseg.SceneError):
        swarmseg.Scene.load(tmp_path / "missing.toml")
    with pytest.raises(OverflowError):
        s.with_seed(-1)


def test_save_rerun_writes_a_recording_the_viewer_reads(tmp_path):
    s = scene("curve-a.toml", steps=100)
    sim = swarmseg.Simulation(s)
    path = tmp_path / "run.rrd"
    sim.save_rerun(str(path), log_every=10)
    sim.run()
    assert path.stat().st_size > 1000
    with pytest.raises(ValueError):
        sim.save_rerun(str(tmp_path / "run.txt"))
    with pytest.raises(ValueError):
        sim.save_rerun(str(tmp_path / "nowhere" / "run.rrd"))
    # What the viewer reads back (tools/rrd-analysis, through Rerun's own reader): the last
    # logged frame is the swarm's final state.
    pytest.importorskip("rerun")
    loader = importlib.machinery.SourceFileLoader("rrd_analysis", str(ROOT / "tools/rrd-analysis"))
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader("rrd_analysis", loader))
    loader.exec_module(module)
    robots, metrics = module.load(str(path))
    last = robots[robots.step == 100].sort_values("robot")
    assert np.allclose(last[["x", "y"]].to_numpy(), sim.positions, atol=1e-6)
    assert list(last.group) == list(sim.groups)
    assert sorted(set(robots.step)) == list(range(0, 101, 10))


def test_sweep_returns_the_runs(tmp_path):
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        f'base = "{(SCENES / "curve-a.toml").as_posix()}"\nruns = 2\nseed = 3\n'
        '[vary]\n"robot.max_force" = [0.5, 1.0]\n[[cases]]\nlabel = "short"\n'
        "set = { steps = 50 }\n"
    )
    runs = swarmseg.sweep(spec, tmp_path / "out")
    rows = runs.to_dict("records") if hasattr(runs, "to_dict") else runs
    assert len(rows) == 4
    assert sorted({r["robot.max_force"] for r in rows}) == [0.5, 1.0]
    assert all(r["steps"] == 50 for r in rows)
    assert (tmp_path / "out" / "summary.md").exists()
    bad = tmp_path / "bad.toml"
    bad.write_text('base = "nope.toml"\nruns = 1\n')
    with pytest.raises(swarmseg.SceneError):
        swarmseg.sweep(bad, tmp_path / "out2")
