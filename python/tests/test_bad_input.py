"""Bad input from Python raises a clear exception and never crashes the interpreter."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rmures
from rmures import _core
from rmures.pettingzoo import parallel_env

SMALL = {
    "graph": {"nodes": [1, 2, 3], "edges": [[1, 2], [2, 3]]},
    "robots": {"count": 2, "start": 1},
    "target": {"motion": "stationary", "start": {"node": 3}},
    "horizon": 4,
    "algorithm": "random_walk",
}


@pytest.fixture()
def penv():
    e = parallel_env(SMALL)
    e.reset(seed=0)
    return e


def test_unknown_agents(penv):
    with pytest.raises(KeyError, match="unknown agent 'robot_7'"):
        penv.step({"robot_0": 0, "robot_1": 0, "robot_7": 0})
    with pytest.raises(KeyError):
        penv.action_space("nobody")
    with pytest.raises(KeyError):
        penv.observation_space(3)


@pytest.mark.parametrize("action", [1.0, "1", None, True, np.float32(1), [1]])
def test_wrong_action_types(penv, action):
    with pytest.raises(TypeError, match="robot_0 must be an integer"):
        penv.step({"robot_0": action, "robot_1": 0})


@pytest.mark.parametrize("action", [-1, 3, 10**30, np.int64(-5)])
def test_out_of_range_actions(penv, action):
    with pytest.raises(ValueError, match="out of range"):
        penv.step({"robot_0": action, "robot_1": 0})
    assert penv.t == 0, "nothing happened"


def test_numpy_integers_and_masked_actions_are_accepted(penv):
    obs, *_ = penv.step({"robot_0": np.int64(1), "robot_1": np.array(0)})
    assert penv.t == 1


def test_missing_actions_and_wrong_containers(penv):
    with pytest.raises(ValueError, match="no action for robot_1"):
        penv.step({"robot_0": 0})
    with pytest.raises(TypeError):
        penv.step([0, 0])


def test_stepping_before_reset_or_after_the_end():
    e = parallel_env(SMALL)
    with pytest.raises(rmures.EpisodeOver, match="reset"):
        e.step({"robot_0": 0, "robot_1": 0})
    with pytest.raises(rmures.EpisodeOver):
        e.state()
    e.reset()
    while e.agents:
        e.step({a: e.stay_action for a in e.agents})
    with pytest.raises(rmures.EpisodeOver, match="ended"):
        e.step({"robot_0": 0, "robot_1": 0})
    assert isinstance(rmures.EpisodeOver("x"), RuntimeError)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"history_discount": math.nan},
        {"history_discount": 1.5},
        {"step_reward": math.inf},
        {"capture_reward": -math.inf},
        {"seed": -1},
        {"seed": 2**64},
        {"cell": 5},
        {"render_mode": "rgb_array"},
    ],
)
def test_bad_environment_arguments(kwargs):
    with pytest.raises((ValueError, IndexError)):
        parallel_env(SMALL, **kwargs)


def test_bad_vector_env_input():
    v = rmures.VectorEnv(SMALL, 4)
    obs = v.reset()
    for bad, err in [
        (np.zeros((4, 2), dtype=np.float64), TypeError),
        (np.zeros((4, 2), dtype=bool), TypeError),
        (np.zeros((4, 3), dtype=np.int64), ValueError),
        (np.zeros((2,), dtype=np.int64), ValueError),
        (np.full((4, 2), 3), ValueError),
        (np.full((4, 2), -1), ValueError),
        (np.full((4, 2), 2**63, dtype=np.uint64), ValueError),
        ([[0, 0]] * 4 + [[0, 0]], ValueError),
        ("0", TypeError),
    ]:
        with pytest.raises(err):
            v.step(bad)
    after = v.observe()
    assert all((a == b).all() for a, b in zip(obs, after)), "a refused step changes nothing"
    with pytest.raises(ValueError, match="env 1, robot 0: action 7"):
        v.step(np.array([[0, 0], [7, 0], [0, 0], [0, 0]]))
    for kwargs in [{"num_envs": 0}, {"num_envs": 2.5}, {"num_envs": 2**40}, {"step_reward": math.nan}, {"seed": -3}]:
        args = {"num_envs": 2, **kwargs}
        with pytest.raises((TypeError, ValueError)):
            rmures.VectorEnv(SMALL, **args)
    with pytest.raises(ValueError):
        v.actions_for(np.zeros((4, 2), dtype=int), np.full((4, 2), 2))


def test_non_finite_numbers_in_experiments_and_plans(quickstart):
    with pytest.raises(ValueError, match="finite"):
        rmures.load(quickstart, {"failure.predeployment": math.nan})
    with pytest.raises(ValueError, match="finite"):
        rmures.load({**SMALL, "failure": {"predeployment": math.inf}})
    with pytest.raises(ValueError, match="finite"):
        rmures.exact("museum", [[1, 2]], failure={"in_execution": math.nan})
    with pytest.raises(rmures.ConfigError):
        rmures.load(quickstart, ["failure.predeployment=.nan"])


def test_bad_plans_and_graph_queries(quickstart):
    exp = rmures.load(quickstart)
    with pytest.raises(ValueError, match=r"paths\[0\]\[2\].*not adjacent"):
        rmures.exact(exp, [[1, 2, 33], [1], [1]])
    with pytest.raises(ValueError, match="3 robots|robots.count"):
        rmures.exact(exp, [[1, 2]])
    with pytest.raises(ValueError, match="not in graph"):
        rmures.exact(exp, [[1, 999], [1], [1]])
    with pytest.raises(TypeError):
        rmures.exact(exp, [[1, True], [1], [1]])
    with pytest.raises(TypeError):
        rmures.exact(exp, "1 2 3")
    with pytest.raises(ValueError, match="empty"):
        rmures.exact("museum", [[]])
    with pytest.raises(TypeError):
        rmures.exact(exp, [[1], [1], [1]], horizon=10)
    with pytest.raises(IndexError):
        rmures.exact(exp, [[1], [1], [1]], cell=3)
    with pytest.raises(rmures.ConfigError, match="museum, office"):
        rmures.graph("musem")
    g = rmures.graph("museum")
    with pytest.raises(ValueError, match="not in graph"):
        g.index(999)
    with pytest.raises(IndexError):
        g.label(70)
    with pytest.raises(ValueError, match="not adjacent"):
        g.action(1, 33)
    with pytest.raises(TypeError):
        g.neighbours(1.5)


def test_bad_load_and_run_arguments(quickstart):
    with pytest.raises(TypeError):
        rmures.load(42)
    with pytest.raises(TypeError):
        rmures.load(quickstart, "robots.count=3")
    with pytest.raises(TypeError):
        rmures.load(rmures.load(quickstart), {"robots.count": 3})
    with pytest.raises(ValueError):
        rmures.run(quickstart, threads=0)
    with pytest.raises(TypeError):
        rmures.load({**SMALL, "evaluation": {"runs": object()}})


def test_a_rust_panic_becomes_an_internal_error():
    with pytest.raises(rmures.InternalError, match="internal error"):
        _core._panic_for_tests()
    assert issubclass(rmures.InternalError, RuntimeError)
