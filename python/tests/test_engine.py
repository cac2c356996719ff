"""rmures.load, rmures.run, rmures.exact and rmures.graph against the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import rmures

REACTIVE = """
name: reactive
seed: 3
graph: museum
robots: {count: 3, start: 1}
target: {motion: reactive_adversarial, count: 3}
failure: {predeployment: 0.1, in_execution: {schedule: [10, 30]}, failed_robots: stationary_sensor}
capture: node_or_swap
horizon: 60
algorithm: {fixed_paths: {paths: [[1, 2, 4, 2, 3], [1, 5, 1, 9, 10, 12, 15], [1, 9, 10, 27, 49, 50]]}}
evaluation: {runs: 3000}
"""


def test_run_matches_the_cli_byte_for_byte(cli, quickstart, tmp_path):
    for name, source in [("quickstart", quickstart), ("reactive", None)]:
        if source is None:
            source = tmp_path / "reactive.yaml"
            source.write_text(REACTIVE)
        a, b = tmp_path / f"{name}-cli", tmp_path / f"{name}-py"
        done = cli("run", str(source), "--out", str(a), "-q", "--threads", "2")
        assert done.returncode == 0, done.stderr
        results = rmures.run(str(source), threads=1, out=b)
        for f in ["results.json", "results.csv", "config.yaml"]:
            assert (a / f).read_bytes() == (b / f).read_bytes(), f"{name}: {f}"
        assert results == json.loads((a / "results.json").read_text())


def test_exact_equals_the_cli_exact_figures(cli, quickstart, tmp_path):
    done = cli("run", str(quickstart), "--out", str(tmp_path), "-q")
    assert done.returncode == 0, done.stderr
    cells = json.loads((tmp_path / "results.json").read_text())["cells"]
    exp = rmures.load(quickstart)
    for i, c in enumerate(cells):
        paths = c["greedy_paths"]
        in_cell = rmures.exact(exp, paths, cell=i)
        rho = c["rho_pre"]
        by_parts = rmures.exact("museum", paths, failure={"predeployment": rho})
        graph_obj = rmures.exact(rmures.graph("museum"), paths, failure={"predeployment": rho})
        for r in (in_cell, by_parts, graph_obj):
            assert r.mean_capture_time == c["exact_mean_capture_time"]
            assert r.resiliency_score == c["exact_resiliency_score"]
            assert r.capture_probability == c["exact_capture_probability"]
        assert len(in_cell.capture_by_step) == c["t_max"] + 1
        assert np.isclose(in_cell.capture_by_step.sum(), in_cell.capture_probability)


def test_exact_of_the_papers_toy_case():
    # Fig. 4: disperse captures with probability 1 - rho, both-to-A with 0.8 (1 - rho^2)
    rho = 0.1
    target = {"motion": "stationary", "start": {"weights": {"A": 0.8, "B": 0.2}}}
    failure = {"predeployment": 0.0, "in_execution": rho}
    disperse = rmures.exact("fig4_toy", [["D", "A"], ["D", "B"]], target=target, failure=failure, horizon=1)
    both = rmures.exact("fig4_toy", [["D", "A"], ["D", "A"]], target=target, failure=failure, horizon=1)
    assert disperse.capture_probability == pytest.approx(1 - rho)
    assert both.capture_probability == pytest.approx(0.8 * (1 - rho**2))


def test_load_takes_paths_text_dicts_and_overrides(quickstart):
    from_path = rmures.load(quickstart)
    from_str = rmures.load(str(quickstart))
    text = quickstart.read_text()
    from_text = rmures.load(text)
    assert from_path.num_cells == from_str.num_cells == from_text.num_cells == 3
    assert from_text.file == "<string>"
    over = rmures.load(quickstart, {"robots.count": 3, "sweep.failure.predeployment": [0.0, 0.5]})
    assert [over.cell_info(i)["label"] for i in range(over.num_cells)] == [
        "failure.predeployment=0.0",
        "failure.predeployment=0.5",
    ]
    as_list = rmures.load(quickstart, ["evaluation.runs=5"])
    assert "runs: 5" in as_list.resolved_yaml()
    doc = {
        "graph": "fig4_toy",
        "robots": {"count": 2},
        "target": {"motion": "stationary", "start": {"weights": {"A": 0.8, "B": 0.2}}},
        "horizon": 1,
        "algorithm": {"fixed_paths": {"paths": [["D", "A"], ["D", "B"]]}},
        "evaluation": {"runs": np.int64(100)},
    }
    exp = rmures.load(doc)
    assert exp.file == "<dict>" and exp.cell_info()["robots"] == 2
    cell = rmures.run(exp)["cells"][0]
    assert cell["exact_capture_probability"] == 1.0
    assert rmures.load(exp) is exp


def test_config_errors_carry_the_clis_message(cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("graph: museum\nrobots: {count: 3, start: 1}\nfailure: {predeployment: 1.5}\nalgorithm: random_walk\n")
    done = cli("validate", str(bad))
    assert done.returncode != 0
    with pytest.raises(rmures.ConfigError) as e:
        rmures.load(bad)
    assert done.stderr.strip() == f"error: {e.value}"
    assert f"{bad}:3" in str(e.value)
    assert e.value.problems[0]["line"] == 3
    assert isinstance(e.value, ValueError)
    with pytest.raises(rmures.ConfigError, match="no such file"):
        rmures.load(tmp_path / "missing.yaml")
    with pytest.raises(rmures.ConfigError, match="expected KEY=VALUE"):
        rmures.load(bad, ["robots.count"])


def test_graph_exposes_nodes_edges_depot_and_neighbours(cli):
    g = rmures.graph("museum")
    assert (g.num_nodes, g.num_edges, g.depot, g.max_degree) == (70, 93, 1, 8)
    assert len(g) == 70 and g.nodes[0] == 1 and len(g.edges) == 93
    assert g.neighbours(1) == [2, 5, 7, 9]
    assert all(g.distance(1, v) == 1 for v in g.neighbours(1))
    assert g.label(g.index(33)) == 33
    assert g.action(1, 5) == 1 and g.action(1, 1) == g.stay_action == 8
    table, masks = g.action_table(), g.action_masks()
    assert table.shape == masks.shape == (70, 9)
    v = g.index(1)
    assert [g.label(u) for u in table[v, :4]] == [2, 5, 7, 9]
    assert list(masks[v]) == [1, 1, 1, 1, 0, 0, 0, 0, 1] and (table[v, 4:] == v).all()
    done = cli("graph", "museum")
    assert g.describe() == done.stdout
    assert g.to_dot() == cli("graph", "museum", "--dot").stdout
    office = rmures.graph("office")
    assert isinstance(office.depot, int) and office.num_nodes == 60
    toy = rmures.graph("fig4_toy")
    assert toy.depot == "D" and sorted(toy.nodes) == ["A", "B", "D"]
