"""
HierGAIL on one's own compound task and one's own demonstrations.

The task: walk right to the end of a corridor, then back to the start. The observation is the position alone,
so the same position calls for "right" on the way out and "left" on the way back: two sub-tasks that no
memoryless policy tells apart. A scripted expert records demonstrations in imitation's format (no sub-task
labels), which HierGAIL is given by path, as a yaml entry's ``demonstrations:`` would give them.

    python examples/own_env_and_demos.py                      # a smoke run, well under a minute
    python examples/own_env_and_demos.py --timesteps 200000   # a budget for learning it
"""

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from imitation.data import serialize
from imitation.data.types import TrajectoryWithRew

from sb3_hgail import HierGAIL
from sb3_hgail.benchmark import evaluate

SMOKE_TIMESTEPS = 8_192
STEP = 0.05


class GoAndReturn(gym.Env):
    """Position x in [0, 1]; action 0 steps left, 1 steps right; success on coming back to 0 after reaching 1."""

    observation_space = gym.spaces.Box(0.0, 1.0, shape=(1,), dtype=np.float32)
    action_space = gym.spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x, self.turned = self.np_random.uniform(0.0, 0.2), False
        return np.array([self.x], dtype=np.float32), {"is_success": False}

    def step(self, action):
        self.x = float(np.clip(self.x + (STEP if action == 1 else -STEP), 0.0, 1.0))
        self.turned = self.turned or self.x >= 1.0
        success = self.turned and self.x <= 0.0
        return np.array([self.x], dtype=np.float32), -1.0, success, False, {"is_success": success}


def expert_demonstrations(env_id: str, n_episodes: int) -> list[TrajectoryWithRew]:
    """Episodes of the scripted expert: right until the far end, then left."""
    env, trajectories = gym.make(env_id), []
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=episode)
        observations, actions, done = [obs], [], False
        while not done:
            actions.append(0 if env.unwrapped.turned else 1)
            obs, _, terminated, truncated, _ = env.step(actions[-1])
            observations.append(obs)
            done = terminated or truncated
        rewards = -np.ones(len(actions), dtype=np.float32)
        trajectories.append(TrajectoryWithRew(np.array(observations), np.array(actions), None, True, rewards))
    return trajectories


parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("--timesteps", type=int, default=SMOKE_TIMESTEPS)
parser.add_argument("--out", type=Path, default=Path("runs/own_env"))
args = parser.parse_args()
th.set_num_threads(1)

gym.register("GoAndReturn-v0", entry_point=GoAndReturn, max_episode_steps=100)
demos = args.out / "demos" / "GoAndReturn-v0"
serialize.save(demos, expert_demonstrations("GoAndReturn-v0", n_episodes=30))

model = HierGAIL("MlpPolicy", "GoAndReturn-v0", demonstrations=demos, n_steps=512, batch_size=256, seed=0,
                 tensorboard_log=str(args.out / "tb"))  # fmt: skip
model.learn(args.timesteps)
result = evaluate(model, "GoAndReturn-v0", n_episodes=20, seed=1_000)
success, mean, std = result["success_rate"], result["return_mean"], result["return_std"]
print(f"GoAndReturn-v0 over 20 episodes: success rate {success:.2f}, return {mean:.1f} +- {std:.1f}")
