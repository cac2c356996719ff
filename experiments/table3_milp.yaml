# Paper Table III, MILP column, reading 1 (the paper's text): every
# functioning robot fails independently at every step with probability rho
# (no pre-deployment failure). Paper protocol otherwise (depot start, target
# uniform away from the depot's neighbourhood, random walk, t_max = 2n, 1000
# Monte Carlo runs). Solver settings as experiments/table3_milp_schedule_n5.yaml.
#
# Not run here: every episode has its own failure history, so the MILP's
# memo hardly helps. Each episode needs about one solve per 5 steps until
# capture or the whole team's failure (6-10 solves), i.e. some 8,000 solves
# of about 2 s per cell: 4-5 CPU-hours per cell, 80 for the table.
# Needs the HiGHS build; one graph and N at a time, e.g.
#   . scripts/milp-env.sh && cargo run --release --features milp -- run experiments/table3_milp.yaml --set 'sweep.graph=[office]' --set 'sweep.robots.count=[3]' --out docs/results/planners/table3_planners_milp_office_n3
# A cheaper look: `--set evaluation.runs=100` (standard error of RS about 0.03).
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
