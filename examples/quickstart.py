"""
HierGAIL through the Python API: train on a compound task from the bundled demonstrations, watch it in
tensorboard, save, reload and act with the sub-task latent carried from step to step.

    python examples/quickstart.py                    # a smoke run, under a minute on one core
    python examples/quickstart.py --timesteps 300000 # the discrete car's budget in zoo_configs/hgail.yml
    tensorboard --logdir runs/quickstart
"""

import argparse

import gymnasium as gym
import numpy as np
import torch as th

from sb3_hgail import HierGAIL
from sb3_hgail.callbacks import HParamCallback, LatentImageCallback

SMOKE_TIMESTEPS = 8_192

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("--timesteps", type=int, default=SMOKE_TIMESTEPS)
args = parser.parse_args()
th.set_num_threads(1)

model = HierGAIL("MlpPolicy", "MountainToyCar-v1", n_steps=256, batch_size=256, seed=0, tensorboard_log="runs/quickstart")
model.learn(args.timesteps, callback=[LatentImageCallback(every_n_rollouts=10), HParamCallback()])
model.save("runs/quickstart/hgail_toycar")
model = HierGAIL.load("runs/quickstart/hgail_toycar")

# One episode: predict returns the latent as its state, to be passed back at the next step.
env = gym.make("MountainToyCar-v1")
obs, _ = env.reset(seed=0)
latent, start, done, steps = None, np.ones(1, dtype=bool), False, 0
while not done:
    action, latent = model.predict(obs, state=latent, episode_start=start, deterministic=True)
    obs, _, terminated, truncated, info = env.step(action)
    start, done, steps = np.zeros(1, dtype=bool), terminated or truncated, steps + 1
print(f"{steps} steps, reached the goal: {info['is_success']}; tensorboard --logdir runs/quickstart")
