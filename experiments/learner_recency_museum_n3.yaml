# Do the failure-blind learners lose to random_walk on MUSEUM N = 3 because
# their greedy policies park the team? In table23_learners_n3's seed-1
# trainings CE-PG, mSAC-Searcher and PD-FAC park 2-3 of 3 robots within the
# first steps, while DRL-Searcher, whose cost carries a recency penalty for
# revisits, parks none and beats random_walk. The test: the same cell with a
# revisit penalty switched on for PD-FAC (`recency: true`, DRL-Searcher's)
# and CE-PG (`revisit_penalty: 0.7`, the authors' code's); one seed.
#   cargo run --release -- run experiments/learner_recency_museum_n3.yaml --out docs/results/learners/learner_recency_museum_n3
name: learner_recency_museum_n3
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
    - {pd_fac: {epochs: 30000, recency: true}}
    - {ce_pg: {epochs: 30000, revisit_penalty: 0.7}}
