# Quickstart: three robots search the MUSEUM graph (70 rooms) for a target
# that random-walks, under the paper's protocol (depot 1, target starting
# uniformly away from the depot, t_max = 2n = 140). One plan is
# followed across three pre-deployment failure probabilities: three fixed
# sweeping paths, evaluated exactly as well as by Monte Carlo. Run it with:   cargo run --release -- run experiments/quickstart.yaml
name: quickstart
seed: 1
graph: museum
robots: {count: 3, start: 1}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}
capture: node
horizon: 2n
algorithm:
  fixed_paths:
    paths:   # greedy "least-visited room next" tours, one per robot, from t = 0
      - [1, 2, 4, 2, 3, 2, 1, 7, 8, 7, 6, 7, 8, 7, 6, 7, 1, 9, 10, 19, 18, 26, 25, 24, 20, 21, 22, 23, 24, 20, 10, 11, 28, 29, 34, 35, 36, 33, 32, 37, 38, 42, 41, 39, 40, 43, 47, 46, 45, 44, 43]
      - [1, 5, 1, 9, 10, 12, 15, 14, 11, 28, 29, 34, 35, 49, 50, 52, 53, 56, 64, 63, 66, 67, 68, 61, 60, 59, 58, 57, 58, 62, 67, 68, 69, 61, 60, 70, 18, 19, 26, 25, 19, 18, 70, 60, 59, 61, 69, 68, 67, 66, 65]
      - [1, 5, 1, 9, 10, 27, 49, 50, 48, 47, 48, 50, 51, 50, 52, 53, 55, 54, 55, 54, 53, 56, 64, 63, 57, 58, 62, 58, 49, 27, 49, 35, 36, 37, 32, 31, 30, 33, 30, 31, 32, 37, 38, 42, 41, 39, 40, 39, 36, 33, 30]
evaluation: {runs: 10000, exact: true}
sweep:
  failure.predeployment: [0.1, 0.2, 0.3]
