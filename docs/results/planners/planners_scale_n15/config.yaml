# Resolved by rmures 0.1.0 from experiments/planners_scale_n15.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: planners_scale_n15
seed: 1
graph:
  grid:
    width: 10
    height: 10
robots:
  count: 15
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.2
  in_execution: 0.0
  failed_robots: withdraw
capture: node
horizon: n
algorithm:
  fhpe:
    horizon: 5
    discount: 0.98
evaluation:
  runs: 50
sweep:
  failure:
  - predeployment: 0.2
    in_execution: 0.0
  - predeployment: 0.0
    in_execution: 0.01
  algorithm:
  - fhpe
  - resilient_planner
  - milp:
      replan_every: 5
      node_limit: 50
