# Paper Table II (pre-deployment failures) for `resilient_planner` with the
# thorough search sized to about 10 CPU s per cell (issue 14): the kicks of
# experiments/table2_planners_thorough.yaml (100 random + 500 guided at
# N = 5) scaled by team size, since a kick's cost grows with the 2^N alive
# sets: 3x at N = 3 (300 + 1500), 2x at N = 4 (200 + 1000), started from
# the independent planner's construction (`construct_score: exact_tail`,
# `construct_passes: 2`; docs/planners.md measures both). Same protocol
# as experiments/table2_planners.yaml (depot start, target uniform away
# from the depot's neighbourhood, random walk, t_max = 2n, exact RS and
# 1000 Monte Carlo runs). docs/planners.md compares it cell by cell with
# an independent planner (scripts/reference_planner.py).
# Run (one thread, so timings.json gives each cell's CPU time):
#   cargo run --release -- run experiments/table2_planners_budget.yaml --threads 1 --out docs/results/planners/budget/table2_planners
name: table2_planners_budget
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
  robots.count+algorithm:
    - [3, {resilient_planner: {kicks: 300, guided_kicks: 1500, construct_score: exact_tail, construct_passes: 2}}]
    - [4, {resilient_planner: {kicks: 200, guided_kicks: 1000, construct_score: exact_tail, construct_passes: 2}}]
    - [5, {resilient_planner: {kicks: 100, guided_kicks: 500, construct_score: exact_tail, construct_passes: 2}}]
  failure.predeployment: [0.1, 0.2, 0.3]
