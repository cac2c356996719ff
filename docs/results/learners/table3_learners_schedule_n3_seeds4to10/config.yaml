# Resolved by rmures 0.1.0 from experiments/table3_learners_schedule_n3.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table3_learners_schedule_n3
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
  in_execution:
    schedule:
    - 8
    - 21
  failed_robots: withdraw
capture: node
horizon: 2n
algorithm:
  v2dn:
    epochs: 30000
    hidden: 64
    learning_rate: 0.01
    epsilon: 0.1
    beta: 0.9
    optimizer: sgd
    grad_clip: 10.0
    seed_offset: 0
    td_target: sarsa
    train_failures: null
    temperature: 1.0
    step_reward: -1.0
    capture_reward: 100.0
    loss: mean
    curve_every: 100
    save_weights: true
evaluation:
  runs: 1000
  exact: true
sweep:
  graph:
  - museum
  - office
  failure.in_execution:
  - schedule:
    - 8
    - 21
  - schedule:
    - 6
    - 14
  - schedule:
    - 4
    - 10
  algorithm:
  - v2dn:
      epochs: 30000
  - vdn:
      epochs: 30000
  seed:
  - 4
  - 5
  - 6
  - 7
  - 8
  - 9
  - 10
