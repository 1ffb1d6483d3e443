"""sb3-hgail: learning compound tasks from unsegmented demonstrations as a Stable-Baselines3 algorithm."""

from sb3_hgail.envs import register_envs

register_envs()

__version__ = "0.1.0"
