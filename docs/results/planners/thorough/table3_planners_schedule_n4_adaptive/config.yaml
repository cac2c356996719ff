# Resolved by rmures 0.1.0 from experiments/table3_planners_schedule_n4.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table3_planners_schedule_n4
seed: 1
graph: museum
robots:
  count: 4
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.0
  in_execution:
    schedule:
    - 6
    - 15
    - 28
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
    rebuild_horizon: null
    mode: auto
    failure_samples: 32
    sampled_rebuilds: 1
    exchanges: 0
    kicks: 0
    reroutes: 0
    guided_kicks: 0
    pair_window: 0
evaluation:
  runs: 1000
sweep:
  graph:
  - museum
  - office
  failure.in_execution:
  - schedule:
    - 6
    - 15
    - 28
  - schedule:
    - 4
    - 10
    - 18
  - schedule:
    - 3
    - 7
    - 13
  algorithm:
  - adaptive_planner:
      kicks: 100
      guided_kicks: 500
