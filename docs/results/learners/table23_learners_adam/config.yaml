# Resolved by rmures 0.1.0 from experiments/table23_learners_adam.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table23_learners_adam
seed: 1
graph: museum
robots:
  count: 3
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.1
  in_execution: 0.0
  failed_robots: withdraw
capture: node
horizon: 2n
algorithm:
  random_walk:
    stay: true
evaluation:
  runs: 1000
sweep:
  seed:
  - 1
  - 2
  - 3
  graph:
  - museum
  - office
  robots.count:
  - 3
  - 4
  - 5
  algorithm:
  - ce_pg:
      epochs: 30000
      optimizer: adam
      learning_rate: 0.001
  - msac_searcher:
      epochs: 30000
      optimizer: adam
      learning_rate: 0.001
  - pd_fac:
      epochs: 30000
      optimizer: adam
      learning_rate: 0.001
  - drl_searcher:
      epochs: 30000
      optimizer: adam
      learning_rate: 0.001
  - random_walk
  failure:
  - predeployment: 0.1
    in_execution: 0.0
    failed_robots: withdraw
  - predeployment: 0.2
    in_execution: 0.0
    failed_robots: withdraw
  - predeployment: 0.3
    in_execution: 0.0
    failed_robots: withdraw
  - predeployment: 0.0
    in_execution: 0.04
    failed_robots: withdraw
  - predeployment: 0.0
    in_execution: 0.06
    failed_robots: withdraw
  - predeployment: 0.0
    in_execution: 0.08
    failed_robots: withdraw
