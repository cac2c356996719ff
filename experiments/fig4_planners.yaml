# Paper Fig. 1 / Fig. 4 toy for the fixed-path planners: two robots at D, rooms
# A and B next to it, target stationary at A w.p. 0.8 and B w.p. 0.2, every
# robot fails at each step w.p. rho. Dispersing (one robot to A, one to B)
# captures at step 1 w.p. 1 - rho, both to A w.p. 0.8 (1 - rho^2): disperse is
# optimal exactly when rho < 0.25. t_max = 2 (with t_max = 1 every plan has
# E[T] = 1); then E[T] = 2 - P(capture at step 1). See greedy_paths in results.json.
#   cargo run --release -- run experiments/fig4_planners.yaml
name: fig4_planners
seed: 1
graph: fig4_toy
robots: {count: 2, start: D}
target: {motion: stationary, start: {weights: {A: 0.8, B: 0.2}}}
failure: {in_execution: 0.1}
horizon: 2
algorithm: resilient_planner
evaluation: {runs: 10000}
sweep:
  failure.in_execution: [0.1, 0.2, 0.24, 0.26, 0.3, 0.4]
  algorithm: [optimal_paths, resilient_planner]
