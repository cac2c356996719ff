# Resolved by rmures 0.1.0 from experiments/fig3_td_error_long.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: fig3_td_error_long
seed: 1
graph: fig3_corridor
robots:
  count: 2
  start: D
target:
  motion: stationary
  start:
    node: G
  count: 1
failure:
  predeployment: 0.3
  in_execution: 0.0
  failed_robots: withdraw
capture: node
horizon: 2
algorithm:
  v2dn:
    epochs: 150000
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
  algorithm:
  - v2dn:
      epochs: 150000
      epsilon: 0.0
  - vdn:
      epochs: 150000
      epsilon: 0.0
      train_failures: true
  seed:
  - 1
  - 2
  - 3
