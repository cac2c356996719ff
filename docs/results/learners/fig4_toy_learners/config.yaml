# Resolved by rmures 0.1.0 from experiments/fig4.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: fig4_toy_learners
seed: 1
graph: fig4_toy
robots:
  count: 2
  start: D
target:
  motion: stationary
  start:
    weights:
      A: 0.8
      B: 0.2
  count: 1
failure:
  predeployment: 0.0
  in_execution: 0.1
  failed_robots: withdraw
capture: node
horizon: 1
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
  algorithm:
  - v2dn:
      epochs: 30000
  - vdn:
      epochs: 30000
      train_failures: true
  - v2dn:
      epochs: 30000
      temperature: 10
  - v2dn:
      epochs: 30000
      temperature: 30
  - v2dn:
      epochs: 30000
      temperature: 100
  - v2dn:
      epochs: 30000
      temperature: 300
  failure.in_execution:
  - 0.1
  - 0.2
  - 0.3
  - 0.4
  seed:
  - 1
  - 2
  - 3
  - 4
  - 5
  - 6
  - 7
  - 8
  - 9
  - 10
