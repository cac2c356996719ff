"""Speed of the Python environments (printed figures, not timed tests).

    target/pyenv/bin/python python/bench.py            # both figures
    target/pyenv/bin/python python/bench.py --seconds 10

- VectorEnv: robot-steps per second on one core, MUSEUM, 5 robots, 1024
  environments (the paper's protocol, pre-deployment failures 0.2), stepped
  with pre-drawn random actions (so the figure is the environment's, not a
  policy's), and again with a random policy drawn in numpy every step.
- ParallelEnv (PettingZoo): steps per second of the same world, one
  environment, a dict of actions built in Python every step.

Beside them, the authors' Python environment: about 190 robot-steps per
second (the figure measured on this machine's CPU, issue 12).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import rmures

#: The authors' environment, robot-steps per second (issue 12).
AUTHORS_ROBOT_STEPS_PER_SECOND = 190.0

WORLD = {
    "name": "bench_museum",
    "seed": 1,
    "graph": "museum",
    "robots": {"count": 5, "start": 1},
    "failure": {"predeployment": 0.2},
    "algorithm": "random_walk",
}


def one_core() -> str:
    """Pins this process to one CPU where the OS allows it."""
    if hasattr(os, "sched_setaffinity"):
        cpu = sorted(os.sched_getaffinity(0))[0]
        os.sched_setaffinity(0, {cpu})
        return f"pinned to CPU {cpu}"
    return "not pinned"


def vector_env(seconds: float, envs: int = 1024, policy: bool = False) -> tuple[float, float]:
    """(robot-steps/s counting every slot's robots, functioning robot-steps/s)."""
    env = rmures.VectorEnv(WORLD, envs)
    rng = np.random.default_rng(0)
    pool = [rng.integers(0, env.num_actions, size=(envs, env.num_robots)) for _ in range(64)]
    obs = env.reset()
    steps, functioning = 0, 0
    start = time.perf_counter()
    while True:
        for k in range(64):
            if policy:
                actions = (rng.random(obs.masks.shape) * obs.masks).argmax(axis=-1)
            else:
                actions = pool[k]
            obs = env.step(actions)
            functioning += int(obs.alive.sum())
        steps += 64
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            break
    return steps * envs * env.num_robots / elapsed, functioning / elapsed


def parallel_env(seconds: float) -> tuple[float, float]:
    """(steps/s, functioning robot-steps/s) of the PettingZoo environment."""
    from rmures.pettingzoo import parallel_env as make

    env = make(WORLD)
    rng = np.random.default_rng(0)
    pool = rng.integers(0, env.stay_action + 1, size=(4096, len(env.possible_agents))).tolist()
    index = {a: i for i, a in enumerate(env.possible_agents)}
    env.reset(seed=0)
    steps, robot_steps = 0, 0
    start = time.perf_counter()
    while True:
        for row in pool:
            if not env.agents:
                env.reset()
                continue
            robot_steps += len(env.agents)
            env.step({a: row[index[a]] for a in env.agents})
            steps += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            break
    return steps / elapsed, robot_steps / elapsed


def main() -> None:
    """Measures and prints."""
    p = argparse.ArgumentParser(description="Speed of rmures' Python environments")
    p.add_argument("--seconds", type=float, default=3.0, help="time per figure")
    args = p.parse_args()
    print(f"rmures {rmures.__version__}, {one_core()}; MUSEUM, 5 robots, pre-deployment failures 0.2")
    v, v_alive = vector_env(args.seconds)
    vp, _ = vector_env(args.seconds, policy=True)
    pz, pz_robots = parallel_env(args.seconds)
    a = AUTHORS_ROBOT_STEPS_PER_SECOND
    print(f"VectorEnv, 1024 envs, pre-drawn actions:  {v / 1e6:6.1f} M robot-steps/s "
          f"({v_alive / 1e6:.1f} M of functioning robots; goal 20 M; {v / a:,.0f} x the authors')")
    print(f"VectorEnv, 1024 envs, numpy random policy: {vp / 1e6:6.1f} M robot-steps/s")
    print(f"ParallelEnv (PettingZoo), one env:        {pz / 1e3:6.1f} k steps/s "
          f"({pz_robots / 1e3:.0f} k robot-steps/s; goal 20 k; {pz_robots / a:,.0f} x the authors')")
    print(f"the authors' Python environment:          {a:6.0f} robot-steps/s")


if __name__ == "__main__":
    main()
