# The best fixed plans we find for k = 1..5 robots with no failures at all,
# under the Table II protocol (depot start, target uniform away from the
# depot's neighbourhood, random walk, t_max = 2n). With no failures a
# closed-loop policy observes only "not caught yet", so its trajectory is a
# fixed plan: these are (upper bounds on) the best any policy can do with k
# robots. Under pre-deployment failures any policy's RS is the mixture over
# the number k of deployed robots of what it does with k, hence at least
# sum_k P(k deployed) * OPT_k; docs/planners.md uses these figures to
# estimate that floor for each Table II cell. Run:
#   cargo run --release -- run experiments/team_size_no_failures.yaml --out docs/results/planners/team_size_no_failures
name: team_size_no_failures
seed: 1
graph: museum
robots: {count: 1}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0}
capture: node
horizon: 2n
algorithm: resilient_planner
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count: [1, 2, 3, 4, 5]
