# Paper Fig. 4(b): do the learners disperse (one robot to A, one to B) or
# conglomerate (both to A) on the one-step toy? Dispersing is optimal exactly
# when rho < 0.25 (capture probability 1 - rho vs 0.8 (1 - rho^2)).
# Paper claim: V2DN disperses at rho = 0.1, 0.2 and conglomerates at 0.3, 0.4;
# VDN (trained with failures) conglomerates already at 0.2.
# Variants: v2dn with a log-sum-exp temperature tau (tau log sum exp(Q/tau));
# tau = 1 is the paper's V2DN. Training with rewards scaled by c is the same
# as tau = 1/c (up to the learning rate), so tau also covers the authors'
# small per-robot rewards (baselines.md divergence 4).
#   cargo run --release -- run experiments/fig4.yaml --out runs/fig4_toy_learners
# Count dispersing cells: greedy_paths[0][1] != greedy_paths[1][1] in results.json
# (experiments/analysis/fig4_count.py prints the table).
name: fig4_toy_learners
seed: 1
graph: fig4_toy
robots: {count: 2, start: D}
target: {motion: stationary, start: {weights: {A: 0.8, B: 0.2}}}
failure: {in_execution: 0.1}
horizon: 1
algorithm: v2dn
evaluation: {runs: 1000, exact: true}
sweep:
  algorithm:
    - {v2dn: {epochs: 30000}}
    - {vdn: {epochs: 30000, train_failures: true}}
    - {v2dn: {epochs: 30000, temperature: 10}}
    - {v2dn: {epochs: 30000, temperature: 30}}
    - {v2dn: {epochs: 30000, temperature: 100}}
    - {v2dn: {epochs: 30000, temperature: 300}}
  failure.in_execution: [0.1, 0.2, 0.3, 0.4]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
