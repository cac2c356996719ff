# Is SGD 0.01 (the paper's Table I) what keeps the four failure-blind
# learners at or above random_walk's RS on MUSEUM N = 3, rho_pre = 0.2?
# The same cell as table23_learners_n3.yaml's, each learner trained with
# Adam 1e-3 (the authors' codes' optimiser) instead; one seed.
#   cargo run --release -- run experiments/learner_adam_museum_n3.yaml --out docs/results/learners/learner_adam_museum_n3
name: learner_adam_museum_n3
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.2, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: random_walk
evaluation: {runs: 1000}
sweep:
  algorithm:
    - random_walk
    - {pd_fac: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {drl_searcher: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {msac_searcher: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {ce_pg: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
