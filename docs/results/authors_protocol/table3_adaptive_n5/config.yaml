# Resolved by rmures 0.1.0 from experiments/authors_protocol/table3.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: authors_table3
seed: 1
graph: museum
robots:
  count: 3
  start: 10
target:
  motion: random_walk
  start:
    node: 66
  training_start:
    uniform_over:
    - 61
    - 66
    - 67
    - 68
    - 69
  count: 1
failure:
  predeployment: 0.0
  in_execution:
    schedule:
    - 8
    - 21
  failed_robots: withdraw
capture: node_or_swap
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
  graph+robots.start+target:
  - - museum
    - 10
    - motion: random_walk
      start:
        node: 66
      training_start:
        uniform_over:
        - 61
        - 66
        - 67
        - 68
        - 69
  - - office
    - 44
    - motion: random_walk
      start:
        node: 54
      training_start:
        uniform_over:
        - 47
        - 48
        - 54
        - 55
        - 59
  robots.count+failure.in_execution:
  - - 5
    - schedule:
      - 5
      - 11
      - 20
      - 33
  - - 5
    - schedule:
      - 3
      - 7
      - 13
      - 21
  - - 5
    - schedule:
      - 2
      - 6
      - 9
      - 16
  algorithm:
  - adaptive_planner
