# Resolved by rmures 0.1.0 from experiments/learner_revisit_office_n45.yaml (defaults written out, --set applied).
# Rerun with: rmures run <this file>
name: learner_revisit_office_n45
seed: 1
graph: office
robots:
  count: 4
target:
  motion: random_walk
  start: uniform_excluding_depot_neighbourhood
  count: 1
failure:
  predeployment: 0.2
  in_execution: 0.0
  failed_robots: withdraw
capture: node
horizon: 2n
algorithm:
  random_walk:
    stay: true
evaluation:
  runs: 1000
sweep:
  robots.count:
  - 4
  - 5
  algorithm:
  - ce_pg:
      epochs: 30000
      revisit_penalty: 0.7
  - ce_pg:
      epochs: 30000
      revisit_penalty: 0.7
      optimizer: adam
      learning_rate: 0.001
  - msac_searcher:
      epochs: 30000
      optimizer: adam
      learning_rate: 0.001
      temperature: 2.0
