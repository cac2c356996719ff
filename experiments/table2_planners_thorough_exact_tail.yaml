# Paper Table II (pre-deployment failures) for `resilient_planner` and
# `adaptive_planner` with the thorough search of issue 14 (100 random and
# 500 guided kicks, as experiments/table2_planners_thorough.yaml) started
# from the independent planner's construction instead of the default one:
# each walk scored by the exact E[T] with the robot gone after it
# (`construct_score: exact_tail`), then every robot built once more against
# the others' finished paths (`construct_passes: 2`). docs/planners.md
# ("An independent yardstick") compares it cell by cell with the default
# construction's thorough search and with the independent planner.
# Run:
#   cargo run --release -- run experiments/table2_planners_thorough_exact_tail.yaml --out docs/results/planners/thorough_exact_tail/table2_planners
name: table2_planners_thorough_exact_tail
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
    - {resilient_planner: {kicks: 100, guided_kicks: 500, construct_score: exact_tail, construct_passes: 2}}
    - {adaptive_planner: {kicks: 100, guided_kicks: 500, construct_score: exact_tail, construct_passes: 2}}
