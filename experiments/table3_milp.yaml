# Paper Table III, MILP column, reading 1 (the paper's text): every
# functioning robot fails independently at every step with probability rho
# (no pre-deployment failure). Paper protocol otherwise (depot start, target
# uniform away from the depot's neighbourhood, random walk, t_max = 2n, 1000
# Monte Carlo runs). Solver settings as experiments/table2_milp.yaml (a
# deterministic budget of 500 LP iterations per solve, about 0.1 s).
#
# Every episode has its own failure history, so the MILP's memo helps only
# along the shared no-failure prefix: 1,400-6,700 solves per (graph, N), i.e.
# 2-15 min on one core; the 18 cells took 44 CPU-minutes.
# Needs the HiGHS build; one graph and N per job (two jobs at a time on two
# cores), e.g.
#   . scripts/milp-env.sh && cargo run --release --features milp -- run experiments/table3_milp.yaml --set 'sweep.graph=[office]' --set 'sweep.robots.count=[3]' --out docs/results/planners/table3_planners_milp_office_n3
name: table3_milp
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: 0.04, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: {milp: {horizon: 5, discount: 0.98, replan_every: 5, node_limit: 50, lp_iteration_limit: 500, formulation: team_flow}}
evaluation: {runs: 1000}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure.in_execution: [0.04, 0.06, 0.08]
