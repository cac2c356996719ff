# Paper Table II (pre-deployment failures) for `resilient_planner` and
# `adaptive_planner` with the thorough search of issue 14: after the
# default construction and descent, 100 random and 500 guided kicks of
# iterated local search, interleaved, each kept only on a strict exact gain
# (docs/planners.md, "Options of the exact search"). Same protocol as
# experiments/table2_planners.yaml (depot start, target uniform away from the
# depot's neighbourhood, random walk, t_max = 2n, exact RS and 1000 Monte
# Carlo runs). About 5-25 CPU s per resilient_planner cell (the timings.json
# of the run directory has each); adaptive_planner re-plans every alive set
# with the same search (up to 30 re-plans at N = 5).
# Run:
#   cargo run --release -- run experiments/table2_planners_thorough.yaml --out docs/results/planners/thorough/table2_planners
name: table2_planners_thorough
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: resilient_planner
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure.predeployment: [0.1, 0.2, 0.3]
  algorithm:
    - {resilient_planner: {kicks: 100, guided_kicks: 500}}
    - {adaptive_planner: {kicks: 100, guided_kicks: 500}}
