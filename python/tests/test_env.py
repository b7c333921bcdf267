"""The PettingZoo environment passes PettingZoo's own API test and does what its doc says."""

import warnings

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
from pettingzoo.test import parallel_api_test  # noqa: E402

import swarmseg  # noqa: E402
from conftest import scene  # noqa: E402
from swarmseg.env import SegregationEnv, nearest_within  # noqa: E402


@pytest.mark.parametrize(
    "name,edits",
    [
        ("curve-a.toml", {"steps": 60}),
        ("curve-a.toml", {"steps": 40, "backend": "rapier", "robot.max_force": 0.5}),
        ("robotarium.toml", {"steps": 30}),
        ("helicoid-3d.toml", {"steps": 30}),
    ],
)
def test_pettingzoo_parallel_api_test(name, edits):
    env = SegregationEnv(scene(name, **edits), k=4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning from the API test is a failure here
        parallel_api_test(env, num_cycles=1000)


def test_spaces_and_observations():
    s = scene("curve-a.toml", steps=10, **{"robot.max_force": 0.3})
    env = SegregationEnv(s, k=3)
    obs, infos = env.reset(seed=1)
    agent = env.possible_agents[0]
    assert np.allclose(env.action_space(agent).high, [0.3, 0.3])
    assert obs[agent].shape == (2 * 2 + 3 * (2 * 2 + 2),) and obs[agent].dtype == np.float32
    assert env.observation_space(agent).contains(obs[agent])
    sim = env.sim
    q, v, g = sim.positions, sim.velocities, sim.groups
    for i, a in enumerate(env.possible_agents):
        o = obs[a]
        assert np.allclose(o[:2], q[i]) and np.allclose(o[2:4], v[i])
        d = np.linalg.norm(q - q[i], axis=1)
        near = [j for j in np.argsort(d, kind="stable") if j != i and d[j] <= s.c][:3]
        for slot in range(3):
            block = o[4 + 6 * slot : 4 + 6 * (slot + 1)]
            if slot < len(near):
                j = near[slot]
                assert np.allclose(block[:2], q[j] - q[i], atol=1e-6)
                assert block[4] == float(g[j] == g[i]) and block[5] == 1.0
            else:
                assert not block.any(), "padding is zeros"


def test_actions_are_the_robots_forces():
    s = scene("curve-a.toml", steps=5, **{"robot.max_force": 1.0})
    env = SegregationEnv(s, k=0)
    env.reset(seed=2)
    q0 = env.sim.positions
    push = {a: np.array([0.5, 0.0], dtype=np.float32) for a in env.agents}
    env.step(push)
    # Ideal backend, 1 kg, one step of dt from rest (semi-implicit Euler): a dt² along x.
    assert np.allclose(env.sim.positions - q0, [[0.5 * s.dt**2, 0.0]] * s.robots)
    with pytest.raises(ValueError, match="shape"):
        env.step({env.agents[0]: np.zeros(3)})
    with pytest.raises(KeyError):
        env.step({"robot_99": np.zeros(2)})


def test_reset_is_reproducible_and_episodes_truncate():
    env = SegregationEnv(scene("curve-a.toml", steps=8), k=2)
    runs = []
    for seed in (5, 5, 6):
        obs, _ = env.reset(seed=seed)
        rewards = []
        while env.agents:
            actions = {a: np.full(2, 0.1, dtype=np.float32) for a in env.agents}
            obs, rew, term, trunc, _ = env.step(actions)
            rewards.append(rew["robot_0"])
            assert not any(term.values())
        assert all(trunc.values()) and env.sim.step_index == 8
        runs.append((env.sim.positions, rewards))
    assert np.array_equal(runs[0][0], runs[1][0]) and runs[0][1] == runs[1][1]
    assert not np.array_equal(runs[0][0], runs[2][0])
    with pytest.raises(RuntimeError, match="reset"):
        env.step({})


def test_default_reward_is_the_decrease_of_M_and_replaceable():
    s = scene("curve-a.toml", steps=3)
    env = SegregationEnv(s, k=1)
    env.reset(seed=1)
    before = env.sim.measures()["segregation_error"]
    rng = np.random.default_rng(4)
    _, rew, *_ = env.step({a: rng.uniform(-1, 1, 2) * 50 for a in env.agents})
    after = env.sim.measures()["segregation_error"]
    assert all(r == pytest.approx(before - after) for r in rew.values()) and before != after
    custom = SegregationEnv(s, reward=lambda sim, b, a: {"robot_1": 2.0})
    custom.reset()
    _, rew, *_ = custom.step({})
    assert rew["robot_1"] == 2.0 and rew["robot_0"] == 0.0
    with pytest.raises(TypeError):
        SegregationEnv(s, reward=3)
    with pytest.raises(ValueError):
        SegregationEnv(s, k=-1)


def test_nearest_within_matches_a_brute_force():
    rng = np.random.default_rng(0)
    q = rng.uniform(0, 3, (60, 2))
    rows, cols = np.nonzero((np.linalg.norm(q[:, None] - q[None], axis=2) <= 1.0) & ~np.eye(60, dtype=bool))
    indptr = np.searchsorted(rows, np.arange(61))
    r, slot, c = nearest_within(q, indptr, cols, 4)
    for i in range(60):
        d = np.linalg.norm(q[cols[indptr[i] : indptr[i + 1]]] - q[i], axis=1)
        want = cols[indptr[i] : indptr[i + 1]][np.argsort(d, kind="stable")][:4]
        assert list(c[r == i][np.argsort(slot[r == i])]) == list(want)


def test_a_scene_path_works_too():
    from conftest import SCENES

    env = SegregationEnv(str(SCENES / "curve-a.toml"))
    assert len(env.possible_agents) == 13
    with pytest.raises(swarmseg.SceneError):
        SegregationEnv(str(SCENES / "missing.toml"))
