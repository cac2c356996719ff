# Resolved by rmures 0.1.0 from experiments/authors_protocol/table3_milp.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: authors_table3_milp
seed: 2024
graph: museum
robots:
  count: 3
  start: 10
target:
  motion: random_walk
  start:
    node: 66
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
  milp:
    horizon: 5
    discount: 0.98
    gap: 0.01
    node_limit: 50
    lp_iteration_limit: 500
    time_limit: 60.0
    warm_start: true
    replan_every: 5
    formulation: team_flow
evaluation:
  runs: 1000
sweep:
  graph+robots.start+target.start:
  - - museum
    - 10
    - node: 66
  - - office
    - 44
    - node: 54
  robots.count+failure.in_execution:
  - - 3
    - schedule:
      - 8
      - 21
  - - 3
    - schedule:
      - 6
      - 14
  - - 3
    - schedule:
      - 4
      - 10
  - - 4
    - schedule:
      - 6
      - 15
      - 28
  - - 4
    - schedule:
      - 4
      - 10
      - 18
  - - 4
    - schedule:
      - 3
      - 7
      - 13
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
