# Paper Fig. 3: mean squared TD error of V2DN vs VDN on the corridor toy.
# Two robots at depot D, path D -> A -> G, target stationary at G, horizon 2.
# "Each robot fails w.p. 0.3 on the way to A" is modelled as pre-deployment
# failure 0.3: a robot failing at step 1 never moves, exactly like one out
# before deployment, and the team value of the first TD step is built from the
# survivors (the composition-conditioned form of baselines.md, Eq. 12-13).
# VDN is the paper's VDN of Fig. 3: trained with failures (train_failures: true).
# Both at paper settings (SGD lr 0.01, r_cap 100, 30000 epochs); epsilon swept
# (0 = the deterministic corridor of the figure; 0.1 = the paper's exploration).
#   cargo run --release -- run experiments/fig3.yaml --out runs/fig3_td_error
# Figure: final_mean_squared_td_error (mean over the last 10% of epochs) in results.json.
name: fig3_td_error
seed: 1
graph: fig3_corridor
robots: {count: 2, start: D}
target: {motion: stationary, start: {node: G}}
failure: {predeployment: 0.3, in_execution: 0.0}
horizon: 2
algorithm: {v2dn: {epochs: 30000}}
evaluation: {runs: 1000, exact: true}
sweep:
  algorithm:
    - {v2dn: {epochs: 30000, epsilon: 0.0}}
    - {vdn: {epochs: 30000, epsilon: 0.0, train_failures: true}}
    - {v2dn: {epochs: 30000, epsilon: 0.1}}
    - {vdn: {epochs: 30000, epsilon: 0.1, train_failures: true}}
  seed: [1, 2, 3]
