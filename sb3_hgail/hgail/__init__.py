from sb3_hgail.hgail.hgail import HierGAIL
from sb3_hgail.hgail.wrapper import LatentSlotVecEnv, TaskTransitionVecEnv

__all__ = ["HierGAIL", "LatentSlotVecEnv", "TaskTransitionVecEnv"]
