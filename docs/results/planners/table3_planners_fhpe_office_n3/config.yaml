# Resolved by rmures 0.1.0 from /tmp/pl/t3i_fhpe_office_n3.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: table3_planners_fhpe_office_n3
seed: 1
graph: museum
robots:
  count: 3
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.0
  in_execution: 0.04
  failed_robots: withdraw
capture: node
horizon: 2n
algorithm:
  fhpe:
    horizon: 5
    discount: 0.98
evaluation:
  runs: 1000
sweep:
  graph:
  - office
  robots.count:
  - 3
  failure.in_execution:
  - 0.04
  - 0.06
  - 0.08
