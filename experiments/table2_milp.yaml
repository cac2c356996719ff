# Paper Table II, MILP column (Asfora et al. 2020; baselines.md section 8):
# pre-deployment failures, the paper's protocol (robots at the depot, target
# uniform away from it, random walk, t_max = 2n, 1000 runs). MILP is a
# deterministic closed-loop planner, so each cell also gets an exact RS from
# one rollout per alive set (2^N rollouts of t_max decisions, memoised).
# Solver settings: FHPE's plan as the warm start, at most 50 branch-and-bound
# nodes and 500 LP iterations per solve (deterministic stops, so reruns are
# bit-for-bit on any machine; the 60 s time limit is a safety net, and its
# hits are counted in timings.json), the `team_flow` encoding, and
# replanning every theta = h = 5 steps (Asfora's cheap variant), which
# makes the 2^N alive-set rollouts affordable; the decisions do not depend on
# rho, so each row of three cells solves once.
# Needs the HiGHS build:  . scripts/milp-env.sh && cargo run --release --features milp -- run experiments/table2_milp.yaml
name: table2_milp
seed: 2024
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1}
horizon: 2n
algorithm: {milp: {horizon: 5, discount: 0.98, replan_every: 5, node_limit: 50, lp_iteration_limit: 500, formulation: team_flow}}
evaluation: {runs: 1000}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure.predeployment: [0.1, 0.2, 0.3]
