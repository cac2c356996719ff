# Does training the four failure-blind learners three times longer (90000
# epochs instead of the paper's 30000) close their gap to the planners on
# the failure-free MUSEUM N = 3 cell (resilient_planner: exact RS about
# 0.147)? The companion of learner_gap_museum_n3.yaml (V2DN and VDN at 30000
# and 90000 epochs and with Adam); the 30000-epoch and Adam models of these
# four are scored on this cell with `rmures eval` (docs/learners.md). Every
# other parameter at its default (docs/yaml.md); one seed.
#   cargo run --release -- run experiments/learner_gap_long_museum_n3.yaml --out docs/results/learners/learner_gap_long_museum_n3
name: learner_gap_long_museum_n3
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: random_walk
evaluation: {runs: 1000}
sweep:
  algorithm:
    - random_walk
    - {ce_pg: {epochs: 90000}}
    - {msac_searcher: {epochs: 90000}}
    - {pd_fac: {epochs: 90000}}
    - {drl_searcher: {epochs: 90000}}
