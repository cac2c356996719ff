# Resolved by rmures 0.1.0 from experiments/fig4_planners.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: fig4_planners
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
horizon: 2
algorithm:
  resilient_planner:
    construct_horizon: 4
    window: 4
    max_sweeps: 30
    polish_evaluations: 3000
    rebuilds: 0
evaluation:
  runs: 10000
sweep:
  failure.in_execution:
  - 0.1
  - 0.2
  - 0.24
  - 0.26
  - 0.3
  - 0.4
  algorithm:
  - optimal_paths
  - resilient_planner
