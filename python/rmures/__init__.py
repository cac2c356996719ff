"""rmures from Python: resilient multirobot efficient search experiments.

A team of robots searches a graph for a moving target while robots fail
silently; results are expected capture times over the horizon (the R-FAC
paper's resiliency score). This package is the Rust engine of rmures with a
Python face:

- :func:`load` checks an experiment (a YAML file, YAML text or a dict) with
  the command line's checks and messages; :func:`run` runs it and returns
  results.json's content, the same numbers as ``rmures run``;
- :func:`exact` scores fixed paths exactly (E[T], RS, capture probability);
- :func:`graph` loads a graph (``museum``, ``office``, a file) for planners;
- :class:`VectorEnv` steps many episodes at once with numpy arrays, and
  :mod:`rmures.pettingzoo` has a PettingZoo ``ParallelEnv``; both run the
  engine's episodes with its random streams.

See docs/python.md for examples.
"""

from __future__ import annotations

import json
import math
import operator
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple, Union

import numpy as np

from . import _core
from ._core import ConfigError, EpisodeOver, Experiment, Graph, InternalError, RunError

__all__ = [
    "ConfigError",
    "EpisodeOver",
    "ExactResult",
    "Experiment",
    "Graph",
    "InternalError",
    "Label",
    "RunError",
    "VectorEnv",
    "VectorObs",
    "VectorStep",
    "exact",
    "graph",
    "load",
    "run",
]

__version__: str = _core.VERSION

#: A node label as experiment files write it: an int or a str.
Label = Union[int, str]

#: What :func:`load` accepts: a path, YAML text, a dict, or a loaded experiment.
Source = Union[str, "os.PathLike[str]", Mapping[str, Any], Experiment]

#: The largest seed (seeds are unsigned 64-bit integers, as in the YAML).
MAX_SEED = 2**64 - 1


def __getattr__(name: str) -> Any:
    """``rmures.pettingzoo`` is imported on first use (it needs pettingzoo and gymnasium)."""
    if name == "pettingzoo":
        import importlib

        return importlib.import_module(".pettingzoo", __name__)
    raise AttributeError(f"module 'rmures' has no attribute {name!r}")


def _looks_like_yaml(s: str) -> bool:
    """True if a string is experiment text rather than a file name."""
    if "\n" in s:
        return True
    if s.endswith((".yaml", ".yml")) or os.path.exists(s):
        return False
    return ":" in s or "{" in s


def _check_finite(value: Any, where: str) -> None:
    """Raises ValueError for a NaN or infinite float anywhere in `value`."""
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            raise ValueError(f"{where}: {value} is not a finite number")
    elif isinstance(value, Mapping):
        for k, v in value.items():
            _check_finite(v, f"{where}.{k}")
    elif isinstance(value, (list, tuple, np.ndarray)):
        for i, v in enumerate(value):
            _check_finite(v, f"{where}[{i}]")


def _plain(value: Any) -> Any:
    """JSON's fallback for numpy values."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot put a {type(value).__name__} into an experiment")


def _to_json(value: Any, where: str) -> str:
    _check_finite(value, where)
    return json.dumps(value, default=_plain, allow_nan=False)


def _override_texts(overrides: Mapping[str, Any] | Sequence[str] | None) -> list[str]:
    """`key=value` texts (as the CLI's --set takes them) from a dict or a list."""
    if overrides is None:
        return []
    if isinstance(overrides, Mapping):
        out = []
        for key, value in overrides.items():
            if not isinstance(key, str):
                raise TypeError(f"override keys are dotted str keys, got {key!r}")
            if isinstance(value, str):
                text = value
            else:
                text = _to_json(value, key)
            out.append(f"{key}={text}")
        return out
    if isinstance(overrides, (str, bytes)):
        raise TypeError("overrides are a dict or a list of 'key=value' strings, not one string")
    out = []
    for o in overrides:
        if not isinstance(o, str):
            raise TypeError(f"overrides are 'key=value' strings, got {o!r}")
        out.append(o)
    return out


def load(source: Source, overrides: Mapping[str, Any] | Sequence[str] | None = None) -> Experiment:
    """Loads and checks an experiment, as ``rmures validate`` does.

    ``source`` is a path (``str`` or ``os.PathLike``), YAML text (a string
    with a newline or a ``key: value``), a dict with the file's structure,
    or an already loaded :class:`Experiment` (returned as it is).
    ``overrides`` are ``--set`` overrides: a dict ``{"robots.count": 5}`` or a
    list of ``"key=value"`` strings. Every problem is reported at once in a
    :class:`ConfigError`, whose message is the CLI's (``file:line:column:
    ...``) and whose ``problems`` attribute lists them.
    """
    if isinstance(source, Experiment):
        if overrides:
            raise TypeError(
                "overrides apply when an experiment is loaded: pass its file, text or dict"
            )
        return source
    sets = _override_texts(overrides)
    if isinstance(source, Mapping):
        text = _core.json_to_yaml(_to_json(dict(source), "experiment"))
        return _core.load_text(text, "<dict>", os.getcwd(), "experiment", sets)
    if isinstance(source, os.PathLike):
        return _core.load_path(os.fspath(source), sets)
    if isinstance(source, str):
        if _looks_like_yaml(source):
            return _core.load_text(source, "<string>", os.getcwd(), "experiment", sets)
        return _core.load_path(source, sets)
    raise TypeError(
        f"an experiment is a path, YAML text, a dict or an Experiment, got {type(source).__name__}"
    )


def _int(value: Any, what: str) -> int:
    """An integer argument (numpy integers too; not a bool, not a float)."""
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{what} must be an integer, got a bool")
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{what} must be an integer, got {value!r}") from None


def _positive_int(value: Any, what: str, top: int) -> int:
    v = _int(value, what)
    if not 1 <= v <= top:
        raise ValueError(f"{what} must be in 1..{top}, got {v}")
    return v


def _index(value: Any, what: str) -> int:
    v = _int(value, what)
    if v < 0:
        raise ValueError(f"{what} must be >= 0, got {v}")
    return v


def _seed(seed: Any) -> int | None:
    """A checked seed (an int in 0..2**64 - 1), or None."""
    if seed is None:
        return None
    v = _index(seed, "seed")
    if v > MAX_SEED:
        raise ValueError(f"seed must be below 2**64, got {v}")
    return v


def _optional_float(value: Any, what: str) -> float | None:
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be a finite number, got {v}")
    return v


def run(
    experiment: Source,
    threads: int | None = None,
    out: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """Runs every cell of an experiment and returns results.json's content.

    The numbers are the CLI's for the same file and seed, whatever
    ``threads`` is (worker threads; default one per core). With ``out``,
    the run's files (results.json, results.csv, config.yaml, timings.json,
    artefacts) are also written there, byte for byte as ``rmures run --out``
    writes them. The GIL is released while the cells run.
    """
    exp = load(experiment)
    if threads is not None:
        threads = _positive_int(threads, "threads", 1024)
    text = _core.run(exp, threads, None if out is None else os.fspath(out))
    return json.loads(text)


@dataclass(frozen=True)
class ExactResult:
    """Exact figures of fixed paths: the ``exact_*`` fields of results.json."""

    #: E[T], the expected capture time (``t_max`` when nothing is caught).
    mean_capture_time: float
    #: RS = E[T] / t_max (smaller is better).
    resiliency_score: float
    #: Probability that a (each) target is caught by ``t_max``.
    capture_probability: float
    #: Expected number of targets caught (K times the capture probability).
    mean_targets_captured: float
    #: P(T = t) for t = 0..t_max.
    capture_by_step: np.ndarray
    #: The largest number of failure states the recursion carried.
    peak_states: int


def _label(value: Any, where: str) -> Label:
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{where}: a node label is an int or a str, got a bool")
    if isinstance(value, str):
        return value
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError(f"{where}: a node label is an int or a str, got {value!r}") from None


def _paths(paths: Any) -> list[list[Label]]:
    if isinstance(paths, (str, bytes)) or not isinstance(paths, (Sequence, np.ndarray)):
        raise TypeError("paths are a list with one list of node labels per robot")
    out = []
    for i, p in enumerate(paths):
        if isinstance(p, (str, bytes)) or not isinstance(p, (Sequence, np.ndarray)):
            raise TypeError(f"paths[{i}] must be a list of node labels, got {p!r}")
        if len(p) == 0:
            raise ValueError(f"paths[{i}] is empty: a path starts at the robot's start node")
        out.append([_label(v, f"paths[{i}][{k}]") for k, v in enumerate(p)])
    return out


def _graph_spec(g: Graph | str | os.PathLike[str]) -> Any:
    """The `graph:` entry of an experiment for a graph, its name or its path."""
    if isinstance(g, Graph):
        spec: dict[str, Any] = {
            "name": g.name,
            "nodes": g.nodes,
            "edges": [list(e) for e in g.edges],
        }
        if g.depot is not None:
            spec["depot"] = g.depot
        return spec
    if isinstance(g, os.PathLike):
        return os.path.abspath(os.fspath(g))
    if isinstance(g, str):
        return os.path.abspath(g) if os.path.exists(g) else g
    raise TypeError(f"a graph is a Graph, a built-in name or a path, got {type(g).__name__}")


def exact(
    world: Experiment | Graph | str | os.PathLike[str],
    paths: Sequence[Sequence[Label]],
    *,
    target: Any = None,
    failure: Any = None,
    capture: str | None = None,
    horizon: int | str | None = None,
    cell: int = 0,
) -> ExactResult:
    """Exact E[T], RS and capture probability of fixed paths.

    ``paths`` has one list of node labels per robot, from ``t = 0`` (so each
    begins at its robot's start node; a path shorter than ``t_max + 1`` stays
    at its end), exactly as ``fixed_paths`` takes them.

    ``world`` is either a loaded :class:`Experiment` (the paths are scored in
    cell ``cell``'s world: graph, robots' starts, target, failures, capture
    rule, horizon) or a graph (a :class:`Graph`, a built-in name such as
    ``"museum"``, or a path), in which case the robots start where the paths
    begin and ``target``, ``failure``, ``capture`` and ``horizon`` are the
    experiment file's fields of those names (defaults as in the YAML:
    a random walk from the paper's start distribution, no failures, ``node``,
    ``2n``). The figures are the CLI's ``exact_*`` figures for the same plan.
    """
    labels = _paths(paths)
    if isinstance(world, Experiment):
        if any(x is not None for x in (target, failure, capture, horizon)):
            raise TypeError(
                "target, failure, capture and horizon describe a world for a graph; "
                "an Experiment has its own (load it with overrides to change them)"
            )
        exp = world
    else:
        doc: dict[str, Any] = {
            "graph": _graph_spec(world),
            "robots": {"count": len(labels), "start": [p[0] for p in labels]},
            "algorithm": {"fixed_paths": {"paths": labels}},
            "evaluation": {"runs": 1},
        }
        for key, value in (("target", target), ("failure", failure), ("capture", capture), ("horizon", horizon)):
            if value is not None:
                doc[key] = value
        exp = load(doc)
        cell = 0
    d = _core.exact_paths(exp, _index(cell, "cell"), labels)
    return ExactResult(**d)


def graph(name_or_path: str | os.PathLike[str]) -> Graph:
    """A graph by built-in name (``museum``, ``office``, ``fig4_toy``,
    ``fig3_corridor``, ``grid10x10``) or a path to a .yaml or .csv graph,
    as ``rmures graph`` reads it."""
    if isinstance(name_or_path, os.PathLike):
        name_or_path = os.fspath(name_or_path)
    if not isinstance(name_or_path, str):
        raise TypeError(f"a graph is a name or a path, got {type(name_or_path).__name__}")
    return _core.load_graph(name_or_path)


class VectorObs(NamedTuple):
    """What every slot of a :class:`VectorEnv` shows (numpy arrays)."""

    #: (num_envs, num_robots) int64: node indices (``graph.label`` names them).
    positions: np.ndarray
    #: (num_envs, num_robots, num_actions) int8: 1 where an action is legal
    #: (a failed robot may only stay).
    masks: np.ndarray
    #: (num_envs, num_robots) bool: functioning robots.
    alive: np.ndarray
    #: (num_envs,) int64: steps taken in each slot's current episode.
    t: np.ndarray
    #: (num_envs,) int64: each slot's current episode index.
    episode: np.ndarray


class VectorStep(NamedTuple):
    """What :meth:`VectorEnv.step` returns: the slots after the step (finished
    episodes already replaced by new ones) and what the step did."""

    #: (num_envs, num_robots) int64: node indices after the step.
    positions: np.ndarray
    #: (num_envs, num_robots, num_actions) int8: legal actions for the next step.
    masks: np.ndarray
    #: (num_envs, num_robots) bool: functioning robots.
    alive: np.ndarray
    #: (num_envs,) int64: steps taken in each slot's (new) episode.
    t: np.ndarray
    #: (num_envs,) int64: each slot's (new) episode index.
    episode: np.ndarray
    #: (num_envs,) float64: the team reward of the step.
    rewards: np.ndarray
    #: (num_envs,) bool: the episode ended by capture or by losing the team.
    terminated: np.ndarray
    #: (num_envs,) bool: the episode ended at the horizon.
    truncated: np.ndarray
    #: (num_envs,) int64: T of the episode that ended in this step, else -1.
    capture_time: np.ndarray
    #: (num_envs,) int64: targets caught in the episode that ended, else -1.
    captured: np.ndarray


class VectorEnv:
    """Many episodes of one experiment cell, stepped together (numpy in and out).

    Each slot runs the engine's episodes with the engine's random streams:
    slot ``i`` of ``num_envs`` runs episodes ``i, i + num_envs, ...`` of the
    seed's streams, so a fixed-path policy stepped here gives exactly the
    Monte Carlo figures of ``rmures run`` (same seed, same episodes). A slot
    whose episode ends is reset in the same step (``VectorStep`` reports the
    finished episode's reward, flags, capture time and targets caught, and
    shows the new episode). An episode that is over at ``t = 0`` (every robot
    failed before deployment, or a target starts on a robot) shows for one
    step with ``t = 0`` and no functioning robot; the next step reports it.

    Actions are ints in ``0..num_actions`` (``num_actions = max_degree + 1``):
    ``k`` moves to the ``k``-th neighbour of the robot's node
    (``graph.neighbours``), ``stay_action`` (the last) stays, masked-out
    actions also stay; entries of failed robots are ignored but must be in
    range. Rewards: ``step_reward`` per step without capture (default -1),
    ``capture_reward`` per target caught (default 100), or the cell's
    learner's (``v2dn``/``vdn``) parameters.
    """

    def __init__(
        self,
        experiment: Source,
        num_envs: int,
        seed: int | None = None,
        *,
        cell: int = 0,
        step_reward: float | None = None,
        capture_reward: float | None = None,
    ) -> None:
        exp = load(experiment)
        num_envs = _positive_int(num_envs, "num_envs", 1 << 20)
        self._core = _core.VectorEnvCore(
            exp,
            _index(cell, "cell"),
            num_envs,
            _seed(seed),
            _optional_float(step_reward, "step_reward"),
            _optional_float(capture_reward, "capture_reward"),
        )
        dims = self._core.dims
        #: Slots.
        self.num_envs: int = dims[0]
        #: Robots per episode.
        self.num_robots: int = dims[1]
        #: Actions per robot (``max_degree + 1``).
        self.num_actions: int = dims[2]
        #: The graph.
        self.graph: Graph = self._core.graph
        #: Nodes.
        self.num_nodes: int = self.graph.num_nodes
        #: The horizon ``t_max``.
        self.t_max: int = self._core.t_max
        #: The action that stays.
        self.stay_action: int = self.num_actions - 1
        #: (num_nodes, num_actions) int64: where each action leads from each node.
        self.action_table: np.ndarray = self.graph.action_table()
        #: ``(step_reward, capture_reward)``.
        self.rewards: tuple[float, float] = self._core.rewards

    @property
    def seed(self) -> int:
        """The seed of the current random streams."""
        return self._core.seed

    def reset(self, seed: int | None = None) -> VectorObs:
        """Every slot back to its first episode (streams of ``seed`` if given)."""
        return VectorObs(*self._core.reset(_seed(seed)))

    def observe(self) -> VectorObs:
        """The slots as they are now."""
        return VectorObs(*self._core.observe())

    def step(self, actions: np.ndarray) -> VectorStep:
        """One step of every slot; ``actions`` is an integer array of shape
        ``(num_envs, num_robots)``. Raises TypeError for a non-integer array
        and ValueError for a wrong shape or an action out of range (then
        nothing changes)."""
        a = np.asarray(actions)
        if a.dtype.kind not in "iu":
            raise TypeError(f"actions must be an integer array, got dtype {a.dtype}")
        if a.shape != (self.num_envs, self.num_robots):
            raise ValueError(
                f"actions must have shape ({self.num_envs}, {self.num_robots}), got {a.shape}"
            )
        if a.dtype.kind == "u" and a.size and int(a.max()) >= self.num_actions:
            raise ValueError(
                f"action {int(a.max())} is out of range: actions are 0..={self.num_actions - 1}"
            )
        a = np.ascontiguousarray(a, dtype=np.int64)
        return VectorStep(*self._core.step(a))

    def actions_for(self, positions: np.ndarray, next_nodes: np.ndarray) -> np.ndarray:
        """The actions that move robots at ``positions`` to ``next_nodes``
        (node indices, same shapes); ValueError if some pair is not adjacent."""
        pos = np.asarray(positions, dtype=np.int64)
        nxt = np.asarray(next_nodes, dtype=np.int64)
        if pos.shape != nxt.shape:
            raise ValueError(f"positions {pos.shape} and next_nodes {nxt.shape} differ in shape")
        n = self.num_nodes
        if pos.size and (pos.min() < 0 or pos.max() >= n or nxt.min() < 0 or nxt.max() >= n):
            raise ValueError(f"node indices must be in 0..{n - 1}")
        hit = self.action_table[pos] == nxt[..., None]
        act = hit.argmax(axis=-1)
        act = np.where(pos == nxt, self.stay_action, act)
        if not hit.any(axis=-1).all():
            raise ValueError("some next node is neither the robot's node nor a neighbour")
        return act.astype(np.int64)

    def __repr__(self) -> str:
        return (
            f"<rmures.VectorEnv {self.num_envs} envs x {self.num_robots} robots on "
            f"{self.graph.name!r}, t_max {self.t_max}>"
        )
