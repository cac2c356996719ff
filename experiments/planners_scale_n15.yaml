# Issue 14: the planners at Fig. 6 scale, 15 robots on {grid: {width: 10, height: 10}}, t_max = n.
# One pre-deployment and one in-execution cell per planner; exact figures
# where the memory budget allows (resilient_planner's fixed paths under
# pre-deployment or per-step failures: 2^N alive sets), Monte Carlo
# (50 episodes) otherwise. resilient_planner switches to its sampled mode
# (more than 8 robots); milp replans every h = 5 steps (theta = h).
# Rerun: rmures run experiments/planners_scale_n15.yaml --out docs/results/planners/planners_scale_n15
# (milp needs a --features milp build).
name: planners_scale_n15
seed: 1
graph: {grid: {width: 10, height: 10}}
robots: {count: 15}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.2, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: n
algorithm: fhpe
evaluation: {runs: 50}
sweep:
  failure:
  - {predeployment: 0.2, in_execution: 0.0}
  - {predeployment: 0.0, in_execution: 0.01}
  algorithm:
  - fhpe
  - resilient_planner
  - {milp: {replan_every: 5, node_limit: 50}}
