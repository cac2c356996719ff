# Resolved by rmures 0.1.0 from /tmp/pl/t3i_resilient_planner_museum_n3.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table3_planners_resilient_planner_museum_n3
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
  resilient_planner:
    construct_horizon: 4
    window: 4
    max_sweeps: 30
    polish_evaluations: 3000
    rebuilds: 0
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
