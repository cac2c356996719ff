"""A PettingZoo ``ParallelEnv`` over any experiment's world.

One agent per robot (``robot_0``, ``robot_1``, ...). Each step every live
robot picks one of ``max_degree + 1`` actions: ``k`` moves to the ``k``-th
neighbour of its node (``Graph.neighbours`` order), the last one stays, and
masked-out actions (``infos[agent]["action_mask"]``, int8) also stay.

The world is the experiment cell's: graph, target motion (reactive
adversarial and several targets included), failure model (schedules
included), capture rule and horizon, with the engine's random streams:
``reset(seed=s)`` starts episode 0 of seed ``s``'s streams and each later
``reset()`` the next episode, so stepping a fixed-path policy reproduces the
engine's episodes. Without a seed the experiment's seed is used.

- Observation (``Box``, float32, length ``2n``): a one-hot of the robot's
  node, then its discounted-history encoding ``s_k = onehot(p_k) + beta
  s_{k-1}`` (paper; ``beta = history_discount``, default the cell's learner's
  or 0.9).
- Reward: the team reward, the same for every robot in the step:
  ``step_reward`` (default -1) without capture, ``capture_reward`` (default
  100) per target caught.
- A robot that fails is terminated in that step and leaves ``agents``;
  robots that fail before deployment are absent from ``agents`` at reset
  (and an episode over at ``t = 0``, a target starting on a robot, has none).
  Capture (of every target) terminates everyone; the horizon truncates
  everyone. When the last robot fails but stationary sensors remain, the rest
  of the episode runs out at once and its rewards are added to that step's.
- ``state()``: per robot a one-hot of its node while it functions, then the
  number of uncaught targets and of sensors on each node, then ``t / t_max``.
- ``render_mode="ansi"``: ``render()`` returns a text picture; ``"human"``
  prints it.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping
from typing import Any

import gymnasium
import numpy as np
from gymnasium.spaces import Box, Discrete
from pettingzoo import AECEnv, ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from . import EpisodeOver, Source, _core, _index, _optional_float, _seed, load

__all__ = ["RmuresParallelEnv", "env", "parallel_env"]

AgentID = str


class RmuresParallelEnv(ParallelEnv[AgentID, np.ndarray, int]):
    """The PettingZoo parallel environment of one experiment cell (see the module's docs)."""

    metadata = {"name": "rmures_v0", "render_modes": ["ansi", "human"], "is_parallelizable": True}

    def __init__(
        self,
        experiment: Source,
        render_mode: str | None = None,
        *,
        cell: int = 0,
        seed: int | None = None,
        history_discount: float | None = None,
        step_reward: float | None = None,
        capture_reward: float | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}"
            )
        exp = load(experiment)
        self._core = _core.ParallelCore(
            exp,
            _index(cell, "cell"),
            _seed(seed),
            _optional_float(history_discount, "history_discount"),
            _optional_float(step_reward, "step_reward"),
            _optional_float(capture_reward, "capture_reward"),
        )
        self.render_mode = render_mode
        n_robots = self._core.num_robots
        n = self._core.num_nodes
        #: The graph (node indices are what observations one-hot encode).
        self.graph = self._core.graph
        self.possible_agents: list[AgentID] = [f"robot_{i}" for i in range(n_robots)]
        self.agents: list[AgentID] = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._num_actions = self._core.num_actions
        #: The action that stays.
        self.stay_action: int = self._num_actions - 1
        high = np.float32(self._core.observation_high)
        self.observation_spaces = {
            a: Box(low=0.0, high=high, shape=(2 * n,), dtype=np.float32) for a in self.possible_agents
        }
        self.action_spaces = {a: Discrete(self._num_actions) for a in self.possible_agents}
        self.state_space = Box(
            low=0.0,
            high=float(max(n_robots, self._core.num_targets, 1)),
            shape=(self._core.state_len,),
            dtype=np.float32,
        )
        self._started = False

    def _agent(self, agent: AgentID) -> int:
        try:
            return self._index[agent]
        except (KeyError, TypeError):
            raise KeyError(
                f"unknown agent {agent!r}: the agents are robot_0 .. robot_{len(self.possible_agents) - 1}"
            ) from None

    def observation_space(self, agent: AgentID) -> gymnasium.spaces.Space:
        """The observation space of ``agent`` (the same object on every call)."""
        return self.observation_spaces[self.possible_agents[self._agent(agent)]]

    def action_space(self, agent: AgentID) -> gymnasium.spaces.Space:
        """The action space of ``agent`` (the same object on every call)."""
        return self.action_spaces[self.possible_agents[self._agent(agent)]]

    def _dicts(
        self, agents: list[AgentID], obs: np.ndarray, masks: np.ndarray
    ) -> tuple[dict[AgentID, np.ndarray], dict[AgentID, dict[str, Any]]]:
        index = self._index
        return (
            {a: obs[index[a]] for a in agents},
            {a: {"action_mask": masks[index[a]]} for a in agents},
        )

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[AgentID, np.ndarray], dict[AgentID, dict[str, Any]]]:
        """Starts the next episode (episode 0 of ``seed``'s streams if given;
        ``options`` are accepted and ignored). Returns observations and infos
        of the robots that function after pre-deployment failures (none if
        the episode is over at ``t = 0``: a target starts on a robot)."""
        obs, masks, alive = self._core.reset(_seed(seed))
        self._started = True
        over = self._core.status()[2] is not None  # a target caught at t = 0, or nobody to search
        self.agents = [] if over else [a for a, up in zip(self.possible_agents, alive) if up]
        out = self._dicts(self.agents, obs, masks)
        if self.render_mode == "human":
            self.render()
        return out

    def _action(self, agent: AgentID, a: Any) -> int:
        last = self._num_actions - 1
        if isinstance(a, (bool, np.bool_)):
            raise TypeError(f"the action of {agent} must be an integer in 0..{last}, got a bool")
        try:
            k = operator.index(a)
        except TypeError:
            raise TypeError(
                f"the action of {agent} must be an integer in 0..{last}, got {a!r}"
            ) from None
        if not 0 <= k <= last:
            raise ValueError(f"the action of {agent} is {k}, out of range 0..{last} ({last} stays)")
        return k

    def step(self, actions: Mapping[AgentID, Any]) -> tuple[
        dict[AgentID, np.ndarray],
        dict[AgentID, float],
        dict[AgentID, bool],
        dict[AgentID, bool],
        dict[AgentID, dict[str, Any]],
    ]:
        """One step: an action for every agent in ``agents`` (actions of
        agents already gone are ignored). Raises KeyError for an unknown
        agent, ValueError for a missing or out-of-range action, TypeError for
        a non-integer one, and :class:`rmures.EpisodeOver` once the episode
        has ended (or before the first reset)."""
        if not self.agents:
            raise EpisodeOver(
                "the episode has ended: call reset() before step()"
                if self._started
                else "call reset() before step()"
            )
        if not isinstance(actions, Mapping):
            raise TypeError(f"actions are a dict from agent to action, got {type(actions).__name__}")
        acts = [self.stay_action] * len(self.possible_agents)
        live = self.agents
        for agent, a in actions.items():
            i = self._agent(agent)
            if agent in live:
                acts[i] = self._action(agent, a)
        if len(actions) < len(live) or any(a not in actions for a in live):
            missing = [a for a in live if a not in actions]
            raise ValueError(f"no action for {', '.join(missing)}")
        obs, masks, alive, reward, failed, end = self._core.step(acts)
        index = self._index
        everyone = end == "captured" or end == "team_lost"
        horizon = end == "horizon"
        terminations = {}
        truncations = {}
        for a in live:
            term = everyone or failed[index[a]]
            terminations[a] = term
            truncations[a] = horizon and not term
        rewards = dict.fromkeys(live, reward)
        observations, infos = self._dicts(live, obs, masks)
        self.agents = [] if end is not None else [a for a in live if alive[index[a]]]
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """The full state (float32, ``state_space``): robots' nodes while they
        function, targets and sensors per node, ``t / t_max``."""
        return self._core.state()

    def render(self) -> str | None:
        """``"ansi"``: the text picture; ``"human"``: prints it; None: warns."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode (use 'ansi' or 'human')")
            return None
        text = self._core.render() if self._started else "(not reset yet)\n"
        if self.render_mode == "human":
            print(text, end="")
            return None
        return text

    @property
    def t(self) -> int:
        """Steps taken in the current episode (0 before the first reset)."""
        return self._core.status()[1] if self._started else 0

    @property
    def episode(self) -> int | None:
        """The current episode's index in its seed's streams (None before the first reset)."""
        return self._core.status()[0] if self._started else None

    def outcome(self) -> tuple[int, int] | None:
        """``(capture_time, targets caught)`` once the episode has ended, else None."""
        return self._core.outcome() if self._started else None

    def close(self) -> None:
        """Nothing to release."""


def parallel_env(experiment: Source, render_mode: str | None = None, **kwargs: Any) -> RmuresParallelEnv:
    """The ``ParallelEnv`` of an experiment (a path, YAML text, dict or
    :class:`rmures.Experiment`); keyword arguments as :class:`RmuresParallelEnv`
    (``cell``, ``seed``, ``history_discount``, ``step_reward``, ``capture_reward``)."""
    return RmuresParallelEnv(experiment, render_mode=render_mode, **kwargs)


def env(experiment: Source, render_mode: str | None = None, **kwargs: Any) -> AECEnv:
    """The same environment as an ``AECEnv`` (``parallel_to_aec``)."""
    return parallel_to_aec(parallel_env(experiment, render_mode=render_mode, **kwargs))
