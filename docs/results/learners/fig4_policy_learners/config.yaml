# Resolved by rmures 0.1.0 from experiments/fig4_policy_learners.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: fig4_policy_learners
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
  algorithm:
  - ce_pg:
      epochs: 30000
  - ce_pg:
      epochs: 30000
      dispersion: 0.0
  - ce_pg:
      epochs: 30000
      dispersion: 50.0
  - msac_searcher:
      epochs: 30000
  - pd_fac:
      epochs: 30000
  - drl_searcher:
      epochs: 30000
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
