# Paper Table II (pre-deployment failures) for `resilient_planner` with the
# search of experiments/table2_planners_budget.yaml (the independent
# planner's construction, then 300 + 1500 kicks at N = 3, 200 + 1000 at
# N = 4, 100 + 500 at N = 5) plus time shifts (issue 14;
# src/algo/planners/shift.rs): after every kick's descent the kicked
# robot's best shift near the kick (`kick_shifts`), and rounds of every
# robot's best shift after the kicks (`shifts: 10`), each kept only on an
# exact gain. About twice the budget search's time (17-30 s a cell here).
# docs/planners.md ("An independent yardstick") compares it cell by cell
# with the independent planner.
# Run (one thread, so timings.json gives each cell's CPU time):
#   cargo run --release -- run experiments/table2_planners_budget_shifts.yaml --threads 1 --out docs/results/planners/budget_shifts/table2_planners
name: table2_planners_budget_shifts
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: resilient_planner
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count+algorithm:
    - [3, {resilient_planner: {kicks: 300, guided_kicks: 1500, construct_score: exact_tail, construct_passes: 2, kick_shifts: true, shifts: 10}}]
    - [4, {resilient_planner: {kicks: 200, guided_kicks: 1000, construct_score: exact_tail, construct_passes: 2, kick_shifts: true, shifts: 10}}]
    - [5, {resilient_planner: {kicks: 100, guided_kicks: 500, construct_score: exact_tail, construct_passes: 2, kick_shifts: true, shifts: 10}}]
  failure.predeployment: [0.1, 0.2, 0.3]
