# Tables II and III for the four learners that train without failures
# (CE-PG, mSAC-Searcher, PD-FAC, DRL-Searcher), trained with Adam 1e-3 (the
# authors' codes' optimiser) instead of the paper's SGD 0.01: does the
# optimiser explain why they lose to random_walk at the paper's settings
# (docs/learners.md, "Do the four failure-blind learners beat random_walk?")
# on every cell, not only on the cells probed by learner_adam_museum_n3.yaml
# and learner_adam_office_n45.yaml? Everything else as
# table23_learners_n{3,4,5}.yaml: 30000 epochs, 3 training seeds, one
# training per graph, team, learner and seed shared by the nine failure
# models (PrepareContext::trained).
#   cargo run --release -- run experiments/table23_learners_adam.yaml --out docs/results/learners/table23_learners_adam
name: table23_learners_adam
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: random_walk
evaluation: {runs: 1000}
sweep:
  seed: [1, 2, 3]
  graph: [museum, office]
  robots.count: [3, 4, 5]
  algorithm:
    - {ce_pg: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {msac_searcher: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {pd_fac: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {drl_searcher: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - random_walk
  failure:
    - {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
    - {predeployment: 0.2, in_execution: 0.0, failed_robots: withdraw}
    - {predeployment: 0.3, in_execution: 0.0, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: 0.04, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: 0.06, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: 0.08, failed_robots: withdraw}
