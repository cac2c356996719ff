# Paper Table II (pre-deployment failures) under the authors' code's
# evaluation protocol (docs/baselines.md divergences 1, 2, 13, 14), every
# algorithm but the MILP (table2_milp.yaml, which needs the `milp` build):
# - the V2DN code's depot: MUSEUM 10, OFFICE 44 (the paper says 1 and 43);
# - the evaluation target always starts at MUSEUM 66 / OFFICE 54, and the
#   learners train on a target starting uniformly on MUSEUM
#   {61, 66, 67, 68, 69} / OFFICE {47, 48, 54, 55, 59}
#   (`target.training_start`; planners do not train and plan from the
#   evaluation start, so they know where the target starts);
# - capture on the node or by an edge swap (`capture: node_or_swap`);
# - greedy test policies here (exact RS); the evaluation script's
#   epsilon = 0.1 at test time is `--set evaluation.epsilon=0.1` on the
#   learners (Monte Carlo, with the greedy policy's exact RS kept in
#   `greedy_exact_resiliency_score`, from the same training).
# Everything else is the paper's text: random walk, t_max = 2n, 1000 runs,
# the paper's learner settings (30000 epochs, docs/learners.md).
# Not here: milp (table2_milp.yaml); optimal_paths
# (tiny instances only); random_walk and fixed_paths (not paper columns).
# The depot, start nodes and graph vary together (a joint sweep key).
# Regenerate (3 training seeds, learners with epsilon = 0.1 and greedy):
#   scripts/regenerate-authors-protocol-results table2
name: authors_table2
seed: 1
graph: museum
robots: {count: 3, start: 10}
target:
  motion: random_walk
  start: {node: 66}
  training_start: {uniform_over: [61, 66, 67, 68, 69]}
failure: {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
capture: node_or_swap
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000}
sweep:
  graph+robots.start+target:
    - [museum, 10, {motion: random_walk, start: {node: 66}, training_start: {uniform_over: [61, 66, 67, 68, 69]}}]
    - [office, 44, {motion: random_walk, start: {node: 54}, training_start: {uniform_over: [47, 48, 54, 55, 59]}}]
  robots.count: [3, 4, 5]
  failure.predeployment: [0.1, 0.2, 0.3]
  algorithm:
    - {v2dn: {epochs: 30000}}
    - {vdn: {epochs: 30000}}
    - {ce_pg: {epochs: 30000}}
    - {msac_searcher: {epochs: 30000}}
    - {pd_fac: {epochs: 30000}}
    - {drl_searcher: {epochs: 30000}}
    - fhpe
    - resilient_planner
    - adaptive_planner
