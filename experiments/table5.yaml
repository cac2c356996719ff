# Paper Table V: the reactive adversarial target (paper Sec. V-F;
# docs/semantics.md): at each step it moves to the node of its closed
# neighbourhood farthest (in hops) from the nearest functioning robot, ties
# uniform. The paper's text otherwise: depot MUSEUM 1 / OFFICE 43, start
# uniform away from the depot, t_max = 2n, same-node capture, 1000 runs.
# Cells: both graphs, N = 3, 4, 5, pre-deployment rho 0.1 / 0.2 / 0.3 and
# in-execution (independent per step) rho 0.04 / 0.06 / 0.08. RS, exact
# where the policy is fixed paths (and for the deterministic planners under
# pre-deployment failures: one rollout per alive set).
# Learners train against the reactive target; V2DN under the cell's
# failures, the others without. FHPE's belief models the target as a random
# walk. resilient_planner optimises its fixed paths against the exact E[T]
# under the reactive rule (with fixed paths the target's reaction depends
# only on where the planned robots are, so the planner's objective is the
# scored one), and adaptive_planner re-plans on the target's posterior under
# the same rule. adaptive_planner is run on the pre-deployment cells only:
# under per-step failures every episode re-plans (one MUSEUM N = 5 cell ran
# over 10 CPU-min and was stopped).
# Algorithms: v2dn (the paper's column), vdn, ce_pg, msac_searcher, pd_fac,
# drl_searcher, fhpe,
# resilient_planner, adaptive_planner. Not here: milp (needs the `milp`
# build, and in-execution cells need Monte Carlo; beyond this run's
# budget); optimal_paths.
#   cargo run --release -- run experiments/table5.yaml --out docs/results/table5
name: table5
seed: 1
graph: museum
robots: {count: 3}
target: {motion: reactive_adversarial, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1}
capture: node
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000}
sweep:
  graph: [museum, office]
  robots.count: [3, 4, 5]
  failure:
    - {predeployment: 0.1}
    - {predeployment: 0.2}
    - {predeployment: 0.3}
    - {in_execution: 0.04}
    - {in_execution: 0.06}
    - {in_execution: 0.08}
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
