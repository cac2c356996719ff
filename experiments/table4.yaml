# Paper Table IV: multi-target search, 20 targets (paper Sec. IV-D, V-E),
# under the paper's text: robots at the depot (MUSEUM 1, OFFICE 43), each
# target starts uniformly away from the depot and random-walks, captured
# targets are removed, t_max = 2n, the episode ends when all are caught or
# every robot has failed. Cells: both graphs, N = 3, 4, 5, pre-deployment
# rho 0.1 / 0.2 / 0.3 and in-execution (independent per step) rho
# 0.04 / 0.06 / 0.08. Reported: `mean_targets_captured` with its 95 %
# half-width, and `exact_mean_targets_captured` (K times the exact capture
# probability) where the policy is fixed paths (greedy learners, the
# fixed-path planner) or FHPE under pre-deployment failures.
# Learners train on 20-target episodes (r_cap = 100 per target caught,
# -1 per step without a capture); V2DN under the cell's failures, the
# others without (the paper's main tables).
# Algorithms: v2dn (the paper's column), vdn, ce_pg, msac_searcher, fhpe,
# resilient_planner. Not here: adaptive_planner (re-plans a single
# target's belief; it refuses several targets); milp (needs the `milp`
# build, and in-execution cells need Monte Carlo with one solve every five
# steps: beyond this run's budget); pd_fac, drl_searcher (they learn the steps until
# a capture, so they refuse several targets); optimal_paths (tiny instances only).
#   cargo run --release -- run experiments/table4.yaml --out docs/results/table4
#   (one algorithm: --set 'sweep.algorithm=[fhpe]')
name: table4
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood, count: 20}
failure: {predeployment: 0.1}
capture: node
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure:
    - {predeployment: 0.1}
    - {predeployment: 0.2}
    - {predeployment: 0.3}
    - {in_execution: 0.04}
    - {in_execution: 0.06}
    - {in_execution: 0.08}
  algorithm:
    - {v2dn: {epochs: 30000}}
    - {vdn: {epochs: 30000}}
    - {ce_pg: {epochs: 30000}}
    - {msac_searcher: {epochs: 30000}}
    - fhpe
    - resilient_planner
