# Paper Table II (pre-deployment failures) for the planners: FHPE (baselines.md
# section 7), the failure-aware fixed-path planner `resilient_planner` and
# `adaptive_planner` (its paths, re-planned for the survivors once a failure
# is seen; exact RS by one rollout per alive set),
# under the paper protocol: robots at the depot (MUSEUM 1, OFFICE 43), target
# uniform away from the depot's neighbourhood, random walk, t_max = 2n,
# 1000 Monte Carlo runs plus the exact RS (fixed paths; FHPE by one rollout
# per alive set). Run:
#   cargo run --release -- run experiments/table2_planners.yaml --out docs/results/planners/table2_planners
#   (one algorithm: add --set sweep.algorithm=[fhpe], [resilient_planner] or [adaptive_planner])
name: table2_planners
seed: 1
graph: museum
robots: {count: 3}   # start: the graph's depot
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
  algorithm: [fhpe, resilient_planner, adaptive_planner]
