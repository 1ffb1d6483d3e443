"""sb3-hgail: learning compound tasks from unsegmented demonstrations as a Stable-Baselines3 algorithm."""

from sb3_hgail.envs import register_envs
from sb3_hgail.hgail import HierGAIL, LatentSlotVecEnv, TaskTransitionVecEnv

register_envs()

__version__ = "0.1.0"
__all__ = ["HierGAIL", "LatentSlotVecEnv", "TaskTransitionVecEnv", "__version__"]
