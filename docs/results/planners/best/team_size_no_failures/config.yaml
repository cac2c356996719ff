# Resolved by rmures 0.1.0 from experiments/team_size_no_failures_best.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: team_size_no_failures_best
seed: 1
graph: museum
robots:
  count: 1
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.0
  in_execution: 0.0
  failed_robots: withdraw
capture: node
horizon: 2n
algorithm:
  resilient_planner:
    construct_horizon: 4
    construct_score: exact_tail
    construct_passes: 2
    window: 4
    max_sweeps: 30
    polish_evaluations: 3000
    rebuilds: 0
    rebuild_horizon: null
    mode: auto
    failure_samples: 32
    sampled_rebuilds: 1
    exchanges: 0
    kicks: 300
    reroutes: 0
    guided_kicks: 1500
    pair_window: 0
    shifts: 10
    shift_span: 48
    kick_shifts: true
evaluation:
  runs: 1000
  exact: true
sweep:
  graph:
  - museum
  - office
  robots.count:
  - 1
  - 2
  - 3
  - 4
  - 5
