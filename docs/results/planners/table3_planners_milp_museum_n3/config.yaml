# Resolved by rmures 0.1.0 from experiments/table3_milp.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table3_milp
seed: 1
graph: museum
robots:
  count: 3
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.0
  in_execution: 0.04
  failed_robots: withdraw
capture: node
horizon: 2n
algorithm:
  milp:
    horizon: 5
    discount: 0.98
    gap: 0.01
    node_limit: 50
    lp_iteration_limit: 500
    time_limit: 60.0
    warm_start: true
    replan_every: 5
    formulation: team_flow
evaluation:
  runs: 1000
sweep:
  graph:
  - museum
  robots.count:
  - 3
  failure.in_execution:
  - 0.04
  - 0.06
  - 0.08
