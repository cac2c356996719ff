# Paper Fig. 6 (scalability): the 10 x 10 grid (`grid10x10`, depot = node 1,
# a corner), t_max = n = 100, N = 1 ... 15, the target uniform away from
# the depot and random-walking, same-node capture, 1000 runs. Two failure
# cases: pre-deployment rho = 0.2 and in-execution (independent per step)
# rho = 0.04 (choice: the paper's Fig. 6 values are not in the shared paper
# data; these are the middle of Table II's and the smallest of Table III's
# columns).
# Algorithms: v2dn (the paper's), vdn, ce_pg, msac_searcher, drl_searcher,
# pd_fac (the last four train without failures, one training per team size),
# fhpe (sequential allocation: linear in N), resilient_planner (exact
# alive-set planning up to 8 robots, sampled failure histories beyond:
# docs/planners.md, "Scale"). scripts/regenerate-issue16-results runs each
# as its own job (fig6_v2dn, fig6_vdn, fig6_ce_pg, ...; 5-60 CPU-min each).
# Not here: adaptive_planner (re-plans with the exact mode: refused beyond
# 8 robots); milp (needs the `milp` build, and one MILP per step, alive team
# and Monte Carlo run: about 0.4 s per episode at N = 15, so 1000 runs x 30
# cells is beyond this run's budget; experiments/planners_scale_n15.yaml
# runs it); optimal_paths (tiny instances only).
# Exact figures: for the greedy learners' fixed paths (n 2^N numbers per
# step: up to 3.3 M at N = 15) and FHPE under pre-deployment failures
# (2^N alive-set rollouts: 330 s at N = 10, doubling with every robot, so
# FHPE's N = 11-15 cells want --set evaluation.exact=false, Monte Carlo
# only); skipped with a reason where too large.
#   cargo run --release -- run experiments/fig6.yaml --out docs/results/fig6
name: fig6
seed: 1
graph: grid10x10
robots: {count: 1}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.2}
capture: node
horizon: n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000}
sweep:
  failure:
    - {predeployment: 0.2}
    - {in_execution: 0.04}
  robots.count: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]
  algorithm:
    - {v2dn: {epochs: 30000}}
    - {vdn: {epochs: 30000}}
    - {ce_pg: {epochs: 30000}}
    - {msac_searcher: {epochs: 30000}}
    - {drl_searcher: {epochs: 30000}}
    - {pd_fac: {epochs: 30000}}
    - fhpe
    - resilient_planner
