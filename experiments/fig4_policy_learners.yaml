# Paper Fig. 4(b) for the four learners that train without failures: do the
# greedy policies of CE-PG, mSAC-Searcher, PD-FAC and DRL-Searcher disperse
# (one robot to A, one to B) or conglomerate (both to A) on the one-step toy?
# Dispersing is optimal exactly when rho < 0.25. The paper says CE-PG
# disperses at every rho; with dispersion (beta) > 0 it is pushed to. These
# learners never see a failure in training, so each trains one model per
# seed, shared by the four rho cells (PrepareContext::trained).
#   cargo run --release -- run experiments/fig4_policy_learners.yaml --out runs/fig4_policy_learners
#   python3 experiments/analysis/fig4_count.py runs/fig4_policy_learners/results.json
name: fig4_policy_learners
seed: 1
graph: fig4_toy
robots: {count: 2, start: D}
target: {motion: stationary, start: {weights: {A: 0.8, B: 0.2}}}
failure: {in_execution: 0.1}
horizon: 1
algorithm: ce_pg
evaluation: {runs: 1000}
sweep:
  algorithm:
    - {ce_pg: {epochs: 30000}}
    - {ce_pg: {epochs: 30000, dispersion: 0.0}}
    - {ce_pg: {epochs: 30000, dispersion: 50.0}}
    - {msac_searcher: {epochs: 30000}}
    - {pd_fac: {epochs: 30000}}
    - {drl_searcher: {epochs: 30000}}
  failure.in_execution: [0.1, 0.2, 0.3, 0.4]
  seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
