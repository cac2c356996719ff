# The failure-free team sizes behind the alive-set floor (docs/results.md),
# planned by the strongest search here (issue 14): the independent
# planner's construction (`construct_score: exact_tail`,
# `construct_passes: 2`), 300 random and 1500 guided kicks, each followed
# by the kicked robot's best time shift (`kick_shifts`), and rounds of
# time shifts after them (`shifts: 10`); docs/planners.md measures each
# move. Without failures only the whole team's alive set holds mass, so
# even N = 5 takes seconds. The floor from these plans:
#   cargo run --release -- compare docs/results/planners/thorough/table2_planners --floor docs/results/planners/best/team_size_no_failures
# Run:
#   cargo run --release -- run experiments/team_size_no_failures_best.yaml --out docs/results/planners/best/team_size_no_failures
name: team_size_no_failures_best
seed: 1
graph: museum
robots: {count: 1}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0}
capture: node
horizon: 2n
algorithm: {resilient_planner: {kicks: 300, guided_kicks: 1500, construct_score: exact_tail, construct_passes: 2, kick_shifts: true, shifts: 10}}
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count: [1, 2, 3, 4, 5]
