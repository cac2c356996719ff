"""The independent reference planner (scripts/reference_planner.py) and
rmures score the same fixed plans alike: two evaluators written apart from
the model's definition (docs/semantics.md). docs/planners.md ("An
independent yardstick") rests on this."""

from __future__ import annotations

import importlib.util
import json

import numpy as np
import pytest

import rmures

from conftest import ROOT

TARGET = {"motion": "random_walk", "start": "uniform_excluding_depot_neighbourhood"}


@pytest.fixture(scope="module")
def ref():
    spec = importlib.util.spec_from_file_location(
        "reference_planner", ROOT / "scripts" / "reference_planner.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def random_plan(m, robots, rng):
    """Random legal walks from the depot, t_max + 1 nodes each (labels)."""
    plans = []
    for _ in range(robots):
        path = [m.depot]
        for _ in range(m.T):
            path.append(int(rng.choice(m.closed[path[-1]])))
        plans.append([m.labels[u] for u in path])
    return plans


@pytest.mark.parametrize("graph,robots,rho", [("museum", 3, 0.2), ("office", 4, 0.1)])
def test_both_evaluators_agree_on_random_plans(ref, graph, robots, rho):
    m = ref.model_for(graph, robots, rho)
    rng = np.random.default_rng(7)
    for _ in range(3):
        paths = random_plan(m, robots, rng)
        theirs = ref.exact_rs(m, m.path_index(paths))
        ours = rmures.exact(graph, paths, target=TARGET, failure={"predeployment": rho})
        assert ours.resiliency_score == pytest.approx(theirs, rel=1e-9)


def test_a_short_plan_is_legal_and_scored_alike(ref):
    m = ref.model_for("museum", 3, 0.3)
    st, used, _ = ref.plan(m, 1.0, 1, log=lambda *a: None)
    st.paths[:, m.T] = st.paths[:, m.T - 1]
    paths = [[m.labels[v] for v in p] for p in st.paths]
    ours = rmures.exact("museum", paths, target=TARGET, failure={"predeployment": 0.3})
    assert ours.resiliency_score == pytest.approx(st.total / m.T, rel=1e-9)
    # and it beats standing still at the depot
    still = rmures.exact("museum", [[paths[0][0]]] * 3, target=TARGET, failure={"predeployment": 0.3})
    assert ours.resiliency_score < still.resiliency_score


def test_the_stored_reference_plans_score_as_the_planner_found():
    cells = json.loads(
        (ROOT / "docs/results/planners/reference/table2_plans/results.json").read_text()
    )["cells"]
    assert len(cells) == 18
    config = (ROOT / "experiments/table2_reference_plans.yaml").read_text()
    for c in cells:
        # each stored plan's comment carries the planner's own figure
        line = next(
            x for x in config.splitlines()
            if x.strip().startswith(f"- [{c['graph']}, {c['robots']}, {c['rho_pre']},")
        )
        theirs = float(line.rsplit("RS ", 1)[1])
        assert c["exact_resiliency_score"] == pytest.approx(theirs, rel=1e-9)


@pytest.mark.parametrize("graph,robots,rho", [("office", 3, 0.1), ("museum", 3, 0.2)])
def test_both_codebases_construct_the_same_plan(ref, graph, robots, rho):
    """`construct_score: exact_tail` with `construct_passes: 2` is the
    independent planner's construction (walks of 4 steps scored by the exact
    E[T] with the robot gone after them, then each robot re-built once
    against the others, kept on a gain), written apart in both: the same
    plan's value, to rounding. A wrong after-walk value on either side
    would pick other walks."""
    m = ref.model_for(graph, robots, rho)
    theirs = ref.construct(m, 4).total / m.T
    exp = f"""
graph: {graph}
robots: {{count: {robots}}}
target: {{motion: random_walk, start: uniform_excluding_depot_neighbourhood}}
failure: {{predeployment: {rho}}}
horizon: 2n
algorithm: {{resilient_planner: {{max_sweeps: 0, construct_horizon: 4, construct_score: exact_tail, construct_passes: 2}}}}
evaluation: {{runs: 1, exact: true}}
"""
    cell = rmures.run(exp, threads=1)["cells"][0]
    assert cell["constructed_resiliency_score"] == pytest.approx(theirs, rel=1e-12)
    assert cell["exact_resiliency_score"] == pytest.approx(theirs, rel=1e-12)
    # the first pass alone is another plan (the second pass gains here)
    first = ref.State(m, np.full((m.N, m.T + 1), m.depot, dtype=np.int64))
    for r in range(m.N):
        first.rolling_plan(r, 0, 4)
    assert first.total / m.T > theirs * (1 + 1e-6)
