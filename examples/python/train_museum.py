"""Trains a tabular learner on MUSEUM through rmures.VectorEnv, then scores
its greedy paths exactly with rmures.exact.

Each robot learns its own table Q[t, node, action] by independent
Q-learning on the team reward (-1 per step, +100 on capture), with
epsilon-greedy exploration over its legal moves. A robot sees only its own
history, and (time, node) is a summary of it, so the greedy policy is one
fixed path per robot: exactly the plans rmures.exact evaluates, under the
same failure model the robots trained with.

    python examples/python/train_museum.py                 # about ten seconds
    python examples/python/train_museum.py --steps 2000    # a quick look

Needs only numpy and rmures (scripts/python-test builds it into target/pyenv).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import rmures


def experiment(robots: int, rho: float, seed: int) -> rmures.Experiment:
    """MUSEUM, the paper's protocol: depot 1, a random-walking target that
    starts away from the depot, t_max = 2n, pre-deployment failures `rho`."""
    return rmures.load(
        {
            "name": "museum_tabular",
            "seed": seed,
            "graph": "museum",
            "robots": {"count": robots, "start": 1},
            "failure": {"predeployment": rho},
            # the environments take the world from the file; the algorithm is unused here
            "algorithm": "random_walk",
        }
    )


def greedy_paths(q: np.ndarray, env: rmures.VectorEnv) -> list[list[rmures.Label]]:
    """Each robot's greedy path from the depot, as node labels for rmures.exact."""
    g, table = env.graph, env.action_table
    legal = g.action_masks().astype(bool)
    start = g.index(1)
    paths = []
    for i in range(env.num_robots):
        v, path = start, [g.label(start)]
        for t in range(env.t_max):
            a = int(np.where(legal[v], q[i, t, v], -np.inf).argmax())
            v = int(table[v, a])
            path.append(g.label(v))
        paths.append(path)
    return paths


def train(
    robots: int = 3,
    rho: float = 0.2,
    steps: int = 30_000,
    envs: int = 256,
    lr: float = 0.1,
    epsilon: float = 0.2,
    seed: int = 1,
    reports: int = 5,
) -> tuple[list[list[rmures.Label]], rmures.ExactResult]:
    """Trains for `steps` batched steps; returns the greedy paths and their exact figures."""
    exp = experiment(robots, rho, seed)
    env = rmures.VectorEnv(exp, envs)
    rng = np.random.default_rng(seed)
    n_r, t_max, n, n_a = env.num_robots, env.t_max, env.num_nodes, env.num_actions
    q = np.zeros((n_r, t_max + 1, n, n_a))
    legal = env.graph.action_masks().astype(bool)
    robot = np.broadcast_to(np.arange(n_r), (envs, n_r))
    obs = env.reset()
    started = time.perf_counter()
    for k in range(1, steps + 1):
        t = np.broadcast_to(obs.t[:, None], (envs, n_r))
        values = np.where(obs.masks.astype(bool), q[robot, t, obs.positions], -np.inf)
        greedy = values.argmax(axis=-1)
        uniform = (rng.random(obs.masks.shape) * obs.masks).argmax(axis=-1)
        actions = np.where(rng.random((envs, n_r)) < epsilon, uniform, greedy)
        step = env.step(actions)
        done = (step.terminated | step.truncated)[:, None]
        # bootstrap from the next (time, node) unless the episode ended
        t1 = np.minimum(t + 1, t_max)
        ahead = np.where(legal[step.positions], q[robot, t1, step.positions], -np.inf).max(axis=-1)
        target = step.rewards[:, None] + np.where(done, 0.0, ahead)
        # robots that moved: functioning before the step and still after it
        # (at an episode's end the next observation is already the new episode's)
        learn = obs.alive & (done | step.alive)
        i, e_t, v, a = robot[learn], t[learn], obs.positions[learn], actions[learn]
        np.add.at(q, (i, e_t, v, a), lr * (target[learn] - q[i, e_t, v, a]))
        obs = rmures.VectorObs(*step[:5])
        if reports and k % max(1, steps // reports) == 0:
            paths = greedy_paths(q, env)
            score = rmures.exact(exp, paths)
            robot_steps = k * envs * n_r
            rate = robot_steps / (time.perf_counter() - started)
            print(
                f"step {k:>7}: greedy paths' exact RS {score.resiliency_score:.3f}, "
                f"P(capture) {score.capture_probability:.3f}  ({rate / 1e6:.1f} M robot-steps/s incl. learning)"
            )
    paths = greedy_paths(q, env)
    return paths, rmures.exact(exp, paths)


def main(argv: list[str] | None = None) -> float:
    """The command line; returns the final exact RS."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robots", type=int, default=3)
    p.add_argument("--rho", type=float, default=0.2, help="pre-deployment failure probability")
    p.add_argument("--steps", type=int, default=30_000, help="batched steps (each steps every env)")
    p.add_argument("--envs", type=int, default=256)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args(argv)
    paths, score = train(args.robots, args.rho, args.steps, args.envs, seed=args.seed)
    stay = rmures.exact(experiment(args.robots, args.rho, args.seed), [[1]] * args.robots)
    print(
        f"learned paths: exact RS {score.resiliency_score:.4f} "
        f"(E[T] {score.mean_capture_time:.2f} of t_max 140; staying at the depot: RS {stay.resiliency_score:.3f})"
    )
    return score.resiliency_score


if __name__ == "__main__":
    main()
