# Paper Tables II and III, N = 3, for the four learners that train without
# failures (CE-PG, mSAC-Searcher, PD-FAC, DRL-Searcher; V2DN and VDN are in
# table2.yaml / table3*.yaml). Such a learner learns the same thing whatever
# the failure model, so the paper trains one model per graph and team
# (baselines.md section 0): every cell of one graph, learner and seed below
# shares one training (PrepareContext::trained), and this one file holds
# Table II (pre-deployment rho 0.1-0.3), Table III as the paper's text reads
# (per-step rho 0.04-0.08) and as the authors' code runs it (schedules).
# Paper scale: 30000 epochs, every other parameter at its default (docs/yaml.md).
# Policy learners (ce_pg, msac_searcher) are sampled at test time (Monte
# Carlo); their greedy policy's exact figures are the exact_* keys.
#   cargo run --release -- run experiments/table23_learners_n3.yaml --out docs/results/learners/table23_learners_n3
name: table23_learners_n3
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: ce_pg
evaluation: {runs: 1000}
sweep:
  seed: [1, 2, 3]
  graph: [museum, office]
  algorithm:
    - {ce_pg: {epochs: 30000}}
    - {msac_searcher: {epochs: 30000}}
    - {pd_fac: {epochs: 30000}}
    - {drl_searcher: {epochs: 30000}}
    - random_walk
  failure:
    - {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
    - {predeployment: 0.2, in_execution: 0.0, failed_robots: withdraw}
    - {predeployment: 0.3, in_execution: 0.0, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: 0.04, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: 0.06, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: 0.08, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: {schedule: [8, 21]}, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: {schedule: [6, 14]}, failed_robots: withdraw}
    - {predeployment: 0.0, in_execution: {schedule: [4, 10]}, failed_robots: withdraw}
