# Probes of the OFFICE discrepancy under the authors' protocol (issue 16):
# OFFICE, N = 3, V2DN, target always at 54 in evaluation, training targets
# uniform on {47, 48, 54, 55, 59}, swap capture, pre-deployment rho
# 0.1 / 0.2 / 0.3, tested greedy (exact) and with epsilon = 0.1 (run with
# --set evaluation.epsilon=0.1: Monte Carlo plus the greedy exact figure),
# from the V2DN code's depot 44 and from the benchmark code's depot 43
# (baselines.md divergence 1).
#   scripts/regenerate-issue16-results office_probes
name: authors_office_probes
seed: 1
graph: office
robots: {count: 3, start: 44}
target:
  motion: random_walk
  start: {node: 54}
  training_start: {uniform_over: [47, 48, 54, 55, 59]}
failure: {predeployment: 0.1}
capture: node_or_swap
horizon: 2n
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000}
sweep:
  robots.start: [44, 43]
  failure.predeployment: [0.1, 0.2, 0.3]
