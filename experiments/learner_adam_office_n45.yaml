# Why do all four failure-blind learners lose to random_walk on OFFICE with
# N = 4 and 5 (table23_learners_n4/_n5), and does the optimiser explain it
# as it does on MUSEUM N = 3 (learner_adam_museum_n3.yaml)? The same cells
# (rho_pre = 0.2, seed 1), each learner trained with Adam 1e-3 (the
# authors' codes' optimiser) instead of the paper's SGD 0.01.
#   cargo run --release -- run experiments/learner_adam_office_n45.yaml --out docs/results/learners/learner_adam_office_n45
name: learner_adam_office_n45
seed: 1
graph: office
robots: {count: 4}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.2, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: random_walk
evaluation: {runs: 1000}
sweep:
  robots.count: [4, 5]
  algorithm:
    - random_walk
    - {drl_searcher: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {pd_fac: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {ce_pg: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {msac_searcher: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
