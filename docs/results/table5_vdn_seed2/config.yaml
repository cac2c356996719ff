# Resolved by rmures 0.1.0 from experiments/table5.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table5
seed: 2
graph: museum
robots:
  count: 3
target:
  motion: reactive_adversarial
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.1
  in_execution: 0.0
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
sweep:
  graph:
  - museum
  - office
  robots.count:
  - 3
  - 4
  - 5
  failure:
  - predeployment: 0.1
  - predeployment: 0.2
  - predeployment: 0.3
  - in_execution: 0.04
  - in_execution: 0.06
  - in_execution: 0.08
  algorithm:
  - vdn:
      epochs: 30000
