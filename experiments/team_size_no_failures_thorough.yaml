# experiments/team_size_no_failures.yaml with the thorough search of issue 14
# (100 random and 500 guided kicks after the default search): better
# stand-ins for OPT_k, the best failure-free fixed plan of k robots, and so
# a lower (better) estimate of Table II's alive-set floor. Run:
#   cargo run --release -- run experiments/team_size_no_failures_thorough.yaml --out docs/results/planners/thorough/team_size_no_failures
name: team_size_no_failures_thorough
seed: 1
graph: museum
robots: {count: 1}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0}
capture: node
horizon: 2n
algorithm: {resilient_planner: {kicks: 100, guided_kicks: 500}}
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count: [1, 2, 3, 4, 5]
