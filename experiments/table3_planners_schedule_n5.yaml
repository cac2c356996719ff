# Paper Table III, reading 2 (the authors' code, baselines.md divergence 7):
# N = 5 robots; at each listed step one functioning robot chosen uniformly
# at random fails (rho = 0.04, 0.06, 0.08 -> [5, 11, 20, 33], [3, 7, 13, 21], [2, 6, 9, 16]), no
# pre-deployment failure. Otherwise the paper protocol (depot start, target
# uniform away from the depot's neighbourhood, random walk, t_max = 2n,
# 1000 runs). resilient_planner: fixed paths, exact RS; FHPE and
# adaptive_planner (re-plans the survivors after each seen failure): Monte Carlo.
# Run:
#   cargo run --release -- run experiments/table3_planners_schedule_n5.yaml --out docs/results/planners/table3_planners_schedule_n5
name: table3_planners_schedule_n5
seed: 1
graph: museum
robots: {count: 5}   # start: the graph's depot
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: {schedule: [5, 11, 20, 33]}, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: resilient_planner
evaluation: {runs: 1000}
sweep:
  graph: [museum, office]
  failure.in_execution: [{schedule: [5, 11, 20, 33]}, {schedule: [3, 7, 13, 21]}, {schedule: [2, 6, 9, 16]}]
  algorithm: [fhpe, resilient_planner, adaptive_planner]
