"""rmures.pettingzoo: PettingZoo's official checks and the episode's rules."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, render_test

import rmures
from rmures.pettingzoo import env, parallel_env

LINE = {
    "graph": {"nodes": [1, 2, 3, 4, 5], "edges": [[1, 2], [2, 3], [3, 4], [4, 5]]},
    "robots": {"count": 3, "start": 1},
    "target": {"motion": "stationary", "start": {"node": 5}},
    "horizon": 6,
    "algorithm": "random_walk",
}


def line(**fields) -> rmures.Experiment:
    return rmures.load({**LINE, **fields})


WORLDS = {
    "quickstart": None,
    "reactive-multi": {
        "target.motion": "reactive_adversarial",
        "target.count": 3,
        "failure.in_execution": {"schedule": [4, 9]},
        "capture": "node_or_swap",
    },
    "sensors": {"failure.in_execution": 0.05, "failure.failed_robots": "stationary_sensor"},
}


@pytest.mark.parametrize("name", WORLDS)
def test_the_official_parallel_checks_pass(quickstart, name):
    exp = rmures.load(quickstart, WORLDS[name])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checks report problems as warnings
        parallel_api_test(parallel_env(exp), num_cycles=1000)
    parallel_seed_test(lambda: parallel_env(exp))
    api_test(env(exp), num_cycles=300)


def test_the_official_render_check_passes(quickstart, capsys):
    exp = rmures.load(quickstart)
    render_test(lambda render_mode=None: env(exp, render_mode=render_mode))
    e = parallel_env(exp, render_mode="ansi")
    e.reset(seed=0)
    picture = e.render()
    assert isinstance(picture, str) and "t = 0/140" in picture and "robot_2" in picture


def test_fixed_paths_reproduce_the_engines_episodes(quickstart):
    runs = 300
    exp = rmures.load(quickstart, {"evaluation.runs": runs, "failure.in_execution": 0.01})
    c = rmures.run(exp)["cells"][1]
    e = parallel_env(exp, cell=1)
    g = e.graph
    paths = c["greedy_paths"]
    total = 0
    for _ in range(runs):
        e.reset()
        while e.agents:
            t = e.t
            acts = {}
            for a in e.agents:
                p = paths[int(a.split("_")[1])]
                here, there = p[min(t, len(p) - 1)], p[min(t + 1, len(p) - 1)]
                acts[a] = g.action(here, there)
            e.step(acts)
        total += e.outcome()[0]
    assert total / runs == c["mean_capture_time"]


def test_observation_is_the_node_and_its_discounted_history():
    e = parallel_env(line(), history_discount=0.5)
    obs, infos = e.reset(seed=0)
    assert e.agents == ["robot_0", "robot_1", "robot_2"]
    o = obs["robot_0"]
    assert o.dtype == np.float32 and o.shape == (10,)
    assert list(o) == [1, 0, 0, 0, 0, 1, 0, 0, 0, 0]
    assert list(infos["robot_0"]["action_mask"]) == [1, 0, 1]
    g = e.graph
    fwd = g.action(1, 2)
    obs, rew, term, trunc, infos = e.step({"robot_0": fwd, "robot_1": e.stay_action, "robot_2": 1})
    assert list(obs["robot_0"]) == [0, 1, 0, 0, 0, 0.5, 1, 0, 0, 0]
    assert list(obs["robot_1"]) == [1, 0, 0, 0, 0, 1.5, 0, 0, 0, 0]
    assert list(obs["robot_2"]) == list(obs["robot_1"]), "a masked-out action stays"
    assert rew == {a: -1.0 for a in e.agents}
    assert all(e.observation_space(a).contains(obs[a]) for a in obs)
    assert e.state().shape == e.state_space.shape
    assert e.state_space.contains(e.state())


def test_capture_terminates_everyone_with_the_capture_reward():
    e = parallel_env(line(target={"motion": "stationary", "start": {"node": 2}}))
    e.reset()
    fwd = e.graph.action(1, 2)
    obs, rew, term, trunc, infos = e.step({a: fwd if a == "robot_0" else e.stay_action for a in e.agents})
    assert rew == {a: 100.0 for a in rew} and all(term.values()) and not any(trunc.values())
    assert e.agents == [] and e.outcome() == (1, 1)
    with pytest.raises(rmures.EpisodeOver):
        e.step({})


def test_the_horizon_truncates_everyone():
    e = parallel_env(line())
    e.reset()
    rewards = []
    while e.agents:
        _, rew, term, trunc, _ = e.step({a: e.stay_action for a in e.agents})
        rewards.append(rew["robot_0"])
    assert rewards == [-1.0] * 6
    assert all(trunc.values()) and not any(term.values()) and e.outcome() == (6, 0)


def test_failures_terminate_that_robot_and_predeployment_failures_are_absent():
    e = parallel_env(line(failure={"predeployment": [1.0, 0.0, 0.0], "in_execution": [0.0, 0.5, 0.0]}))
    for seed in range(5):
        obs, _ = e.reset(seed=seed)
        assert e.agents == ["robot_1", "robot_2"] and set(obs) == {"robot_1", "robot_2"}
        assert "robot_0" in e.possible_agents
        failed_at = None
        while e.agents:
            before = list(e.agents)
            _, rew, term, trunc, _ = e.step({a: e.stay_action for a in e.agents})
            assert set(term) == set(before)
            if "robot_1" in before and "robot_1" not in e.agents and e.agents:
                assert term["robot_1"] and not term["robot_2"]
                failed_at = True
        if failed_at:
            break
    assert failed_at, "robot_1 fails with probability 0.5 per step"


def test_a_team_out_before_deployment_has_no_agents():
    e = parallel_env(line(failure={"predeployment": 1.0}))
    obs, infos = e.reset()
    assert e.agents == [] and obs == {} and e.outcome() == (6, 0)
    with pytest.raises(rmures.EpisodeOver):
        e.step({})
    sensors = parallel_env(
        line(
            failure={"predeployment": 1.0, "failed_robots": "stationary_sensor"},
            target={"motion": "random_walk", "start": {"node": 3}},
        )
    )
    sensors.reset(seed=1)
    assert sensors.agents == [] and sensors.outcome() is not None


def test_a_capture_at_t0_leaves_no_agents():
    e = parallel_env(line(target={"motion": "stationary", "start": {"node": 1}}))
    obs, infos = e.reset()
    assert e.agents == [] and obs == {} and e.outcome() == (0, 1)


def test_seeds_repeat_and_reset_moves_on():
    e = parallel_env(rmures.load(LINE, {"target.motion": "random_walk", "target.start": "uniform"}))
    assert e.episode is None and e.t == 0
    e.reset(seed=3)
    first = e.state().tolist()
    assert e.episode == 0
    e.reset()
    assert e.episode == 1
    e.reset(seed=3)
    assert e.episode == 0 and e.state().tolist() == first


def test_black_death_keeps_a_fixed_team(quickstart):
    from pettingzoo.utils.wrappers import BlackDeathParallelV4

    exp = rmures.load(quickstart, {"failure.in_execution": 0.05})
    e = BlackDeathParallelV4(parallel_env(exp))
    for seed in range(3):
        obs, infos = e.reset(seed=seed)
        team = list(e.agents)
        while e.agents:
            obs, rew, term, trunc, infos = e.step({a: e.action_space(a).sample() for a in e.agents})
            assert set(obs) == set(team)
