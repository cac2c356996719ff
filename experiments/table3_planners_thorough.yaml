# Paper Table III, reading 1 (every functioning robot fails independently at
# every step with probability rho), for `resilient_planner` with the
# thorough search of issue 14: after the default construction and descent,
# 100 random and 500 guided kicks of iterated local search, interleaved,
# each kept only on a strict exact gain (docs/planners.md, "Options of the
# exact search"). Same protocol as experiments/table3_planners.yaml (depot
# start, target uniform away from the depot's neighbourhood, random walk,
# t_max = 2n, 1000 Monte Carlo runs) with the fixed paths' exact RS. About
# 4-25 CPU s per cell (the run directory's timings.json has each).
# Run:
#   cargo run --release -- run experiments/table3_planners_thorough.yaml --out docs/results/planners/thorough/table3_planners
name: table3_planners_thorough
seed: 1
graph: museum
robots: {count: 3}   # start: the graph's depot
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: 0.04, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: resilient_planner
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure.in_execution: [0.04, 0.06, 0.08]
  algorithm:
    - {resilient_planner: {kicks: 100, guided_kicks: 500}}
