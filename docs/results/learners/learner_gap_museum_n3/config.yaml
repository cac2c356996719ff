# Resolved by rmures 0.1.0 from experiments/learner_gap_museum_n3.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: learner_gap_museum_n3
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
  resilient_planner:
    construct_horizon: 4
    window: 4
    max_sweeps: 30
    polish_evaluations: 3000
    rebuilds: 0
    mode: auto
    failure_samples: 32
    sampled_rebuilds: 1
    exchanges: 0
    kicks: 0
evaluation:
  runs: 1000
sweep:
  algorithm:
  - resilient_planner
  - v2dn:
      epochs: 30000
  - v2dn:
      epochs: 90000
  - v2dn:
      epochs: 30000
      optimizer: adam
      learning_rate: 0.001
  - vdn:
      epochs: 30000
  - vdn:
      epochs: 90000
  - vdn:
      epochs: 30000
      optimizer: adam
      learning_rate: 0.001
