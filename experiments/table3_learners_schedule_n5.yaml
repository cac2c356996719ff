# Paper Table III, V2DN and VDN columns, reading 2: the authors' code's
# in-execution failures (baselines.md divergence 7): at each listed step one
# functioning robot, chosen uniformly, fails; N - 1 failures in all. The
# schedules for N = 5 stand for rho = 0.04, 0.06, 0.08 (in that order).
# Reading 1 (independent per-step failures) is table3.yaml.
#   cargo run --release -- run experiments/table3_learners_schedule_n5.yaml --out runs/table3_learners_schedule_n5
name: table3_learners_schedule_n5
seed: 1
graph: museum
robots: {count: 5}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.0, in_execution: {schedule: [5, 11, 20, 33]}, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  failure.in_execution: [{schedule: [5, 11, 20, 33]}, {schedule: [3, 7, 13, 21]}, {schedule: [2, 6, 9, 16]}]
  algorithm: [{v2dn: {epochs: 30000}}, {vdn: {epochs: 30000}}]
