# Paper Table II, MILP column, under the authors' code's evaluation protocol
# (authors_protocol/table2.yaml says what that is): depot MUSEUM 10 /
# OFFICE 44, the target always at MUSEUM 66 / OFFICE 54 (the MILP plans
# from that start), swap capture, t_max = 2n, 1000 runs plus the exact RS
# (one rollout per alive set). Solver settings as experiments/table2_milp.yaml.
# Needs the HiGHS build:
#   . scripts/milp-env.sh && cargo run --release --features milp -- run experiments/authors_protocol/table2_milp.yaml
name: authors_table2_milp
seed: 2024
graph: museum
robots: {count: 3, start: 10}
target: {motion: random_walk, start: {node: 66}}
failure: {predeployment: 0.1}
capture: node_or_swap
horizon: 2n
algorithm: {milp: {horizon: 5, discount: 0.98, replan_every: 5, node_limit: 50, lp_iteration_limit: 500, formulation: team_flow}}
evaluation: {runs: 1000}
sweep:
  graph+robots.start+target.start:
    - [museum, 10, {node: 66}]
    - [office, 44, {node: 54}]
  robots.count: [3, 4, 5]
  failure.predeployment: [0.1, 0.2, 0.3]
