# Resolved by rmures 0.1.0 from experiments/learner_gap_long_museum_n3.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: learner_gap_long_museum_n3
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
  algorithm:
  - random_walk
  - ce_pg:
      epochs: 90000
  - msac_searcher:
      epochs: 90000
  - pd_fac:
      epochs: 90000
  - drl_searcher:
      epochs: 90000
