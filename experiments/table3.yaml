# Paper Table III (in-execution failures), V2DN and VDN columns, reading 1:
# every functioning robot fails independently at every step w.p. rho
# (the paper's text; semantics.md). Reading 2, the authors' code's failure
# schedules (baselines.md divergence 7), is in table3_learners_schedule_n{3,4,5}.yaml.
# No pre-deployment failure (choice, as the code). V2DN trains under the
# cell's failure model; VDN trains without failures (paper main table).
#   cargo run --release -- run experiments/table3.yaml --out runs/table3_learners
name: table3_learners
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: 0.04, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure.in_execution: [0.04, 0.06, 0.08]
  algorithm: [{v2dn: {epochs: 30000}}, {vdn: {epochs: 30000}}]
