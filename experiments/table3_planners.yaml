# Paper Table III (in-execution failures) for the planners, reading 1: the
# paper's text, every functioning robot fails independently at every step
# with probability rho (no pre-deployment failure). Paper protocol: depot
# start (MUSEUM 1, OFFICE 43), target uniform away from the depot's
# neighbourhood, random walk, t_max = 2n, 1000 runs. resilient_planner gives
# fixed paths (exact RS); FHPE is closed-loop and reacts to frozen positions,
# so it has Monte Carlo figures only. Run:
#   cargo run --release -- run experiments/table3_planners.yaml --out docs/results/planners/table3_planners
# Reading 2 (the authors' code's failure schedules) is table3_planners_schedule.yaml.
name: table3_planners
seed: 1
graph: museum
robots: {count: 3}   # start: the graph's depot
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: 0.04, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: resilient_planner
evaluation: {runs: 1000}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure.in_execution: [0.04, 0.06, 0.08]
  algorithm: [fhpe, resilient_planner]
