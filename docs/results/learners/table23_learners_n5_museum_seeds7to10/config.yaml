# Resolved by rmures 0.1.0 from experiments/table23_learners_n5.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table23_learners_n5
seed: 1
graph: museum
robots:
  count: 5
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
  ce_pg:
    epochs: 30000
    hidden: 64
    learning_rate: 0.01
    beta: 0.9
    dispersion: 0.5
    gamma: 1.0
    optimizer: sgd
    grad_clip: 10.0
    seed_offset: 0
    train_failures: false
    step_reward: -1.0
    capture_reward: 100.0
    clamp_log_prob: false
    revisit_penalty: null
    curve_every: 100
    save_weights: true
evaluation:
  runs: 1000
sweep:
  seed:
  - 7
  - 8
  - 9
  - 10
  graph:
  - museum
  algorithm:
  - ce_pg:
      epochs: 30000
  - msac_searcher:
      epochs: 30000
  - pd_fac:
      epochs: 30000
  - drl_searcher:
      epochs: 30000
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
  - predeployment: 0.0
    in_execution:
      schedule:
      - 5
      - 11
      - 20
      - 33
    failed_robots: withdraw
  - predeployment: 0.0
    in_execution:
      schedule:
      - 3
      - 7
      - 13
      - 21
    failed_robots: withdraw
  - predeployment: 0.0
    in_execution:
      schedule:
      - 2
      - 6
      - 9
      - 16
    failed_robots: withdraw
