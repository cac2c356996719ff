# How far is each learner's greedy policy from the planners on the
# failure-free MUSEUM N = 3 cell (resilient_planner: exact RS about 0.147),
# and does training longer (90000 epochs instead of 30000) or with Adam
# (learning rate 1e-3, the authors' code's optimiser) close the gap? If a
# variant closes it, the paper-scale figure is the budget's limit, not the
# method's. Every learner at its defaults otherwise (docs/yaml.md); one seed.
# The four learners that train without failures are not trained here: their
# Table II models (table23_learners_n3) and Adam models
# (learner_adam_museum_n3) are the same as they would be on this cell, so
# `rmures eval` scores their weights on it (docs/learners.md gives the
# commands); their 90000-epoch runs were not made (about 10 CPU-min each).
#   cargo run --release -- run experiments/learner_gap_museum_n3.yaml --out docs/results/learners/learner_gap_museum_n3
name: learner_gap_museum_n3
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: resilient_planner
evaluation: {runs: 1000}
sweep:
  algorithm:
    - resilient_planner
    - {v2dn: {epochs: 30000}}
    - {v2dn: {epochs: 90000}}
    - {v2dn: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
    - {vdn: {epochs: 30000}}
    - {vdn: {epochs: 90000}}
    - {vdn: {epochs: 30000, optimizer: adam, learning_rate: 0.001}}
