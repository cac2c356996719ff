# Paper Table III, MILP column, reading 2 (the authors' failure schedules,
# baselines.md divergence 7), N = 5: at each listed step one functioning
# robot chosen uniformly fails (rho = 0.04, 0.06, 0.08 -> [5, 11, 20, 33], [3, 7, 13, 21],
# [2, 6, 9, 16]). Paper protocol otherwise (depot start, target uniform away from
# the depot's neighbourhood, random walk, t_max = 2n, 1000 Monte Carlo runs;
# a schedule has 5! = 120 failure histories, and the MILP's decisions are
# memoised by history). Solver settings as experiments/table2_milp.yaml.
# Needs the HiGHS build; one graph per job (two at a time on two cores):
#   . scripts/milp-env.sh && cargo run --release --features milp -- run experiments/table3_milp_schedule_n5.yaml --set 'sweep.graph=[museum]' --out docs/results/planners/table3_planners_schedule_n5_milp_museum
name: table3_milp_schedule_n5
seed: 1
graph: museum
robots: {count: 5}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: {schedule: [5, 11, 20, 33]}, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: {milp: {horizon: 5, discount: 0.98, replan_every: 5, node_limit: 50, lp_iteration_limit: 500, formulation: team_flow}}
evaluation: {runs: 1000}
sweep:
  graph: [museum, office]
  failure.in_execution: [{schedule: [5, 11, 20, 33]}, {schedule: [3, 7, 13, 21]}, {schedule: [2, 6, 9, 16]}]
