# Paper Table II (pre-deployment failures), V2DN and VDN columns.
# Protocol of the paper (semantics.md): depot = graph depot (MUSEUM 1, OFFICE 43),
# target starts uniformly away from the depot and random-walks, t_max = 2n.
# V2DN trains under the cell's failure model (one model per cell); VDN, as in
# the paper's main table, trains without failures (train_failures: false).
# Paper scale: 30000 epochs, SGD lr 0.01, epsilon 0.1, beta 0.9, hidden 64,
# r_cap 100, step reward -1 (grad-norm clip 10: not in the paper, see docs/learners.md).
#   cargo run --release -- run experiments/table2.yaml --out runs/table2_learners
# Reduced scale or one algorithm: replace the swept list, e.g.
#   --set 'sweep.algorithm=[{v2dn: {epochs: 3000}}]'
name: table2_learners
seed: 1
graph: museum
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000, exact: true}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure.predeployment: [0.1, 0.2, 0.3]
  algorithm: [{v2dn: {epochs: 30000}}, {vdn: {epochs: 30000}}]
