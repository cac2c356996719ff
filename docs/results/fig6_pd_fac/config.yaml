# Resolved by rmures 0.1.0 from experiments/fig6.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: fig6
seed: 1
graph: grid10x10
robots:
  count: 1
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.2
  in_execution: 0.0
  failed_robots: withdraw
capture: node
horizon: n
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
  failure:
  - predeployment: 0.2
  - in_execution: 0.04
  robots.count:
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
  - 11
  - 12
  - 13
  - 14
  - 15
  algorithm:
  - pd_fac:
      epochs: 30000
