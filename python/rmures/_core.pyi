"""Type stubs of the native module ``rmures._core`` (Rust, PyO3).

The public API is the ``rmures`` package; this module is private, but its
``Experiment`` and ``Graph`` classes and its exceptions are re-exported there.
"""

from typing import Any

import numpy as np
import numpy.typing as npt

Label = int | str

VERSION: str

class ConfigError(ValueError):
    """An experiment (file, YAML text, dict or overrides) has problems; the
    message is the CLI's, with file, line and column."""

    #: One dict per problem: ``file``, ``line``, ``column``, ``message``, ``note``.
    problems: list[dict[str, Any]]

class RunError(RuntimeError):
    """Running or evaluating failed (an illegal move, an exact evaluation over
    its limits, an algorithm this build lacks)."""

class EpisodeOver(RuntimeError):
    """The environment's episode has ended (or was never started)."""

class InternalError(RuntimeError):
    """A bug in rmures (a Rust panic caught at the boundary)."""

class Experiment:
    """A checked experiment: its cells, each a compiled world."""

    @property
    def name(self) -> str:
        """Its name (the ``name`` field, or the file's stem)."""
    @property
    def file(self) -> str:
        """The file it came from (``<string>`` or ``<dict>`` for text and dicts)."""
    @property
    def num_cells(self) -> int:
        """Number of cells of the sweep (1 without a sweep)."""
    def resolved_yaml(self) -> str:
        """The resolved experiment as YAML (defaults written out, overrides applied)."""
    def cell_info(self, cell: int = 0) -> dict[str, Any]:
        """Cell facts: index, label, sweep, algorithm, robots, nodes, t_max,
        targets, seed, starts."""
    def graph(self, cell: int = 0) -> Graph:
        """The graph of a cell."""

class Graph:
    """A search graph (undirected, connected, unit-cost) with labelled nodes."""

    @property
    def name(self) -> str:
        """The graph's name."""
    @property
    def num_nodes(self) -> int:
        """Number of nodes."""
    @property
    def num_edges(self) -> int:
        """Number of undirected edges."""
    @property
    def max_degree(self) -> int:
        """The largest degree."""
    @property
    def num_actions(self) -> int:
        """Actions per robot in the environments (``max_degree + 1``)."""
    @property
    def stay_action(self) -> int:
        """The action that stays (``max_degree``)."""
    @property
    def nodes(self) -> list[Label]:
        """Node labels, by index."""
    @property
    def edges(self) -> list[tuple[Label, Label]]:
        """Edges as label pairs, in the graph's order."""
    @property
    def depot(self) -> Label | None:
        """The depot's label, or None."""
    def index(self, label: Label) -> int:
        """The dense index (0..num_nodes) of a node label."""
    def label(self, index: int) -> Label:
        """The label of a dense index."""
    def neighbours(self, node: Label) -> list[Label]:
        """Neighbours of a node, in action order."""
    def distance(self, a: Label, b: Label) -> int:
        """Hop distance between two nodes."""
    def action(self, a: Label, b: Label) -> int:
        """The action that moves from ``a`` to ``b`` (equal nodes: stay)."""
    def action_table(self) -> npt.NDArray[np.int64]:
        """(num_nodes, num_actions): the node index each action leads to."""
    def action_masks(self) -> npt.NDArray[np.int8]:
        """(num_nodes, num_actions): 1 where an action is legal."""
    def describe(self) -> str:
        """The description ``rmures graph NAME`` prints."""
    def to_dot(self) -> str:
        """Graphviz DOT text."""
    def __len__(self) -> int: ...

def load_path(path: str, overrides: list[str]) -> Experiment:
    """Loads an experiment file with ``key=value`` overrides."""

def load_text(text: str, file: str, dir: str, stem: str, overrides: list[str]) -> Experiment:
    """Loads an experiment from YAML text."""

def json_to_yaml(json: str) -> str:
    """JSON text to block-style YAML text."""

def run(experiment: Experiment, threads: int | None = None, out: str | None = None) -> str:
    """Runs every cell; returns results.json's text (and writes the run to ``out``)."""

def exact_paths(experiment: Experiment, cell: int, paths: list[list[Label]]) -> dict[str, Any]:
    """Exact figures of fixed paths in a cell's world."""

def load_graph(name: str) -> Graph:
    """A graph by built-in name or path."""

class VectorEnvCore:
    """Many episodes of one cell stepped together (``rmures.VectorEnv`` wraps it)."""

    def __init__(
        self,
        experiment: Experiment,
        cell: int,
        num_envs: int,
        seed: int | None = None,
        step_reward: float | None = None,
        capture_reward: float | None = None,
    ) -> None: ...
    @property
    def seed(self) -> int: ...
    @property
    def dims(self) -> tuple[int, int, int]: ...
    @property
    def t_max(self) -> int: ...
    @property
    def graph(self) -> Graph: ...
    @property
    def rewards(self) -> tuple[float, float]: ...
    def reset(self, seed: int | None = None) -> list[np.ndarray]: ...
    def observe(self) -> list[np.ndarray]: ...
    def step(self, actions: npt.NDArray[np.int64]) -> list[np.ndarray]: ...

class ParallelCore:
    """One episode at a time (``rmures.pettingzoo`` wraps it)."""

    def __init__(
        self,
        experiment: Experiment,
        cell: int,
        seed: int | None = None,
        history_discount: float | None = None,
        step_reward: float | None = None,
        capture_reward: float | None = None,
    ) -> None: ...
    @property
    def num_robots(self) -> int: ...
    @property
    def num_nodes(self) -> int: ...
    @property
    def num_actions(self) -> int: ...
    @property
    def t_max(self) -> int: ...
    @property
    def num_targets(self) -> int: ...
    @property
    def history_discount(self) -> float: ...
    @property
    def observation_high(self) -> float: ...
    @property
    def state_len(self) -> int: ...
    @property
    def graph(self) -> Graph: ...
    @property
    def rewards(self) -> tuple[float, float]: ...
    def reset(self, seed: int | None = None) -> list[Any]: ...
    def step(self, actions: list[int]) -> list[Any]: ...
    def status(self) -> tuple[int, int, str | None]: ...
    def outcome(self) -> tuple[int, int] | None: ...
    def nodes(self) -> tuple[list[int], list[int], list[int]]: ...
    def state(self) -> npt.NDArray[np.float32]: ...
    def render(self) -> str: ...

def _panic_for_tests() -> None:
    """Panics in Rust (for the tests: arrives as InternalError)."""
