# Resolved by rmures 0.1.0 from experiments/table2_planners_budget_shifts.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table2_planners_budget_shifts
seed: 1
graph: museum
robots:
  count: 3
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
  resilient_planner:
    construct_horizon: 4
    construct_score: potential
    construct_passes: 1
    window: 4
    max_sweeps: 30
    polish_evaluations: 3000
    rebuilds: 0
    rebuild_horizon: null
    mode: auto
    failure_samples: 32
    sampled_rebuilds: 1
    exchanges: 0
    kicks: 0
    reroutes: 0
    guided_kicks: 0
    pair_window: 0
    shifts: 0
    shift_span: 48
    kick_shifts: false
evaluation:
  runs: 1000
  exact: true
sweep:
  graph:
  - museum
  - office
  robots.count+algorithm:
  - - 3
    - resilient_planner:
        kicks: 300
        guided_kicks: 1500
        construct_score: exact_tail
        construct_passes: 2
        kick_shifts: true
        shifts: 10
  - - 4
    - resilient_planner:
        kicks: 200
        guided_kicks: 1000
        construct_score: exact_tail
        construct_passes: 2
        kick_shifts: true
        shifts: 10
  - - 5
    - resilient_planner:
        kicks: 100
        guided_kicks: 500
        construct_score: exact_tail
        construct_passes: 2
        kick_shifts: true
        shifts: 10
  failure.predeployment:
  - 0.1
  - 0.2
  - 0.3
