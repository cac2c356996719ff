# Paper Table III (in-execution failures) under the authors' code's
# evaluation protocol (see authors_protocol/table2.yaml: depot MUSEUM 10 /
# OFFICE 44, evaluation target at 66 / 54, training targets uniform on five
# nodes, swap capture, greedy test policies; epsilon = 0.1 by --set) with
# the code's in-execution failures (baselines.md divergence 7): at each
# listed step one functioning robot, chosen uniformly, fails, N - 1 failures
# in all, no pre-deployment failure. The schedule depends on N and on the
# column rho = 0.04 / 0.06 / 0.08, so team size and schedule vary together.
# V2DN trains under the schedule; VDN, CE-PG and mSAC-Searcher without
# failures (the paper's main tables).
# Not here: milp (table3_milp.yaml); optimal_paths (tiny instances only).
# Regenerate: scripts/regenerate-authors-protocol-results table3
name: authors_table3
seed: 1
graph: museum
robots: {count: 3, start: 10}
target:
  motion: random_walk
  start: {node: 66}
  training_start: {uniform_over: [61, 66, 67, 68, 69]}
failure: {predeployment: 0.0, in_execution: {schedule: [8, 21]}, failed_robots: withdraw}
capture: node_or_swap
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000}
sweep:
  graph+robots.start+target:
    - [museum, 10, {motion: random_walk, start: {node: 66}, training_start: {uniform_over: [61, 66, 67, 68, 69]}}]
    - [office, 44, {motion: random_walk, start: {node: 54}, training_start: {uniform_over: [47, 48, 54, 55, 59]}}]
  robots.count+failure.in_execution:
    - [3, {schedule: [8, 21]}]
    - [3, {schedule: [6, 14]}]
    - [3, {schedule: [4, 10]}]
    - [4, {schedule: [6, 15, 28]}]
    - [4, {schedule: [4, 10, 18]}]
    - [4, {schedule: [3, 7, 13]}]
    - [5, {schedule: [5, 11, 20, 33]}]
    - [5, {schedule: [3, 7, 13, 21]}]
    - [5, {schedule: [2, 6, 9, 16]}]
  algorithm:
    - {v2dn: {epochs: 30000}}
    - {vdn: {epochs: 30000}}
    - {ce_pg: {epochs: 30000}}
    - {msac_searcher: {epochs: 30000}}
    - {pd_fac: {epochs: 30000}}
    - {drl_searcher: {epochs: 30000}}
    - fhpe
    - resilient_planner
    - adaptive_planner
