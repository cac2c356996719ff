# CE-PG and mSAC-Searcher still lose to random_walk on OFFICE N = 4, 5 with
# Adam (learner_adam_office_n45.yaml): their greedy teams collapse onto 5-10
# of the graph's 60-70 nodes. Does a cost on revisits spread them out? CE-PG
# with its code's revisit penalty (decay 0.7, baselines.md section 3) under
# the paper's SGD and under Adam 1e-3; mSAC-Searcher with Adam 1e-3 and a
# 4x entropy temperature (2.0: a flatter policy in training). The same
# cells (rho_pre = 0.2, seed 1).
#   cargo run --release -- run experiments/learner_revisit_office_n45.yaml --out docs/results/learners/learner_revisit_office_n45
name: learner_revisit_office_n45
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
    - {ce_pg: {epochs: 30000, revisit_penalty: 0.7}}
    - {ce_pg: {epochs: 30000, revisit_penalty: 0.7, optimizer: adam, learning_rate: 0.001}}
    - {msac_searcher: {epochs: 30000, optimizer: adam, learning_rate: 0.001, temperature: 2.0}}
