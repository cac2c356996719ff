"""rmures.VectorEnv: the engine's episodes and random streams, many at a time."""

from __future__ import annotations

import numpy as np
import pytest

import rmures

WORLDS = [
    {},
    {"failure.in_execution": 0.02, "failure.failed_robots": "stationary_sensor", "evaluation.exact": False},
    {"failure.in_execution": {"schedule": [5, 20]}},
    {"target.motion": "reactive_adversarial", "target.count": 3, "capture": "node_or_swap"},
    {"target.start": "uniform", "sweep.failure.predeployment": [0.9, 0.5, 0.95]},
]


def fixed_path_policy(env: rmures.VectorEnv, paths: list[list[int]]):
    """A function from a VectorObs to the actions that follow `paths` (labels)."""
    g = env.graph
    t_max = env.t_max
    idx = np.array([[g.index(v) for v in p] + [g.index(p[-1])] * (t_max + 1 - len(p)) for p in paths])
    robots = np.arange(env.num_robots)[None, :]

    def act(obs: rmures.VectorObs) -> np.ndarray:
        nxt = idx[robots, np.minimum(obs.t, t_max - 1)[:, None] + 1]
        nxt = np.where(obs.alive, nxt, obs.positions)
        return env.actions_for(obs.positions, nxt)

    return act


def episodes(env: rmures.VectorEnv, act, per_slot: int):
    """Capture times and targets caught of each slot's first `per_slot` episodes."""
    obs = env.reset()
    times = [[] for _ in range(env.num_envs)]
    caught = [[] for _ in range(env.num_envs)]
    while min(len(t) for t in times) < per_slot:
        step = env.step(act(obs))
        for k in np.flatnonzero(step.capture_time >= 0):
            if len(times[k]) < per_slot:
                times[k].append(int(step.capture_time[k]))
                caught[k].append(int(step.captured[k]))
        obs = rmures.VectorObs(*step[:5])
    return np.array(times), np.array(caught)


@pytest.mark.parametrize("world", WORLDS, ids=lambda w: ",".join(w) or "quickstart")
def test_fixed_paths_reproduce_the_engines_monte_carlo_mean_exactly(quickstart, world):
    slots, per_slot = 64, 24
    exp = rmures.load(quickstart, {**world, "evaluation.runs": slots * per_slot})
    results = rmures.run(exp)["cells"]
    for cell in (0, 2):
        c = results[cell]
        env = rmures.VectorEnv(exp, slots, cell=cell)
        times, caught = episodes(env, fixed_path_policy(env, c["greedy_paths"]), per_slot)
        runs = slots * per_slot
        assert int(times.sum()) / runs == c["mean_capture_time"]
        assert int(caught.sum()) / runs / c["targets"] == c["capture_rate"]


def test_a_seed_gives_that_seeds_episodes(quickstart):
    exp = rmures.load(quickstart, {"seed": 12345, "evaluation.runs": 512})
    c = rmures.run(exp)["cells"][1]
    env = rmures.VectorEnv(quickstart, 32, seed=12345, cell=1)
    assert env.seed == 12345
    times, _ = episodes(env, fixed_path_policy(env, c["greedy_paths"]), 16)
    assert int(times.sum()) / 512 == c["mean_capture_time"]
    env.reset(seed=1)
    assert env.seed == 1


def test_many_runs_agree_with_the_exact_resiliency_score(quickstart):
    exp = rmures.load(quickstart)
    paths = rmures.run(rmures.load(quickstart, {"evaluation.runs": 1}))["cells"][2]["greedy_paths"]
    exact = rmures.exact(exp, paths, cell=2)
    env = rmures.VectorEnv(exp, 1024, cell=2, seed=99)
    times, _ = episodes(env, fixed_path_policy(env, paths), 40)
    mean = times.mean()
    se = times.std(ddof=1) / np.sqrt(times.size)
    assert abs(mean - exact.mean_capture_time) < 4 * se
    assert abs(mean / env.t_max - exact.resiliency_score) < 4 * se / env.t_max


def test_shapes_rewards_and_auto_reset(quickstart):
    env = rmures.VectorEnv(quickstart, 8, cell=0)
    obs = env.reset()
    assert obs.positions.shape == (8, 3) and obs.positions.dtype == np.int64
    assert obs.masks.shape == (8, 3, 9) and obs.masks.dtype == np.int8
    assert obs.alive.dtype == np.bool_ and (obs.t == 0).all()
    assert list(obs.episode) == list(range(8))
    assert env.rewards == (-1.0, 100.0)
    stay = np.full((8, 3), env.stay_action)
    seen_end = False
    for _ in range(env.t_max + 2):
        step = env.step(stay)
        assert set(np.unique(step.rewards)) <= {-1.0, 0.0, 100.0}
        ended = step.terminated | step.truncated
        assert ((step.capture_time >= 0) == ended).all()
        if ended.any():
            seen_end = True
            k = np.flatnonzero(ended)
            assert (step.t[k] == 0).all() and (step.episode[k] >= 8).all()
    assert seen_end
    # failed robots may only stay
    dead = ~step.alive
    assert (step.masks[dead][:, : env.stay_action] == 0).all()
    assert (step.masks[..., env.stay_action] == 1).all()


def test_custom_rewards():
    env = rmures.VectorEnv(
        {
            "graph": {"nodes": [1, 2, 3], "edges": [[1, 2], [2, 3]]},
            "robots": {"count": 1, "start": 1},
            "target": {"motion": "stationary", "start": {"node": 3}},
            "horizon": 4,
            "algorithm": {"fixed_paths": {"paths": [[1, 2, 3]]}},
        },
        2,
        step_reward=-0.5,
        capture_reward=10,
    )
    g = env.graph
    obs = env.reset()
    towards = np.array([[g.action(1, 2)], [env.stay_action]])
    s1 = env.step(towards)
    assert list(s1.rewards) == [-0.5, -0.5]
    s2 = env.step(np.array([[g.action(2, 3)], [env.stay_action]]))
    assert list(s2.rewards) == [10.0, -0.5]
    assert list(s2.terminated) == [True, False] and list(s2.capture_time) == [2, -1]
    assert s2.episode[0] == 2 and s2.t[0] == 0
