from sb3_hgail.hgail.hgail import HierGAIL
from sb3_hgail.hgail.wrapper import TaskTransitionVecEnv

__all__ = ["HierGAIL", "TaskTransitionVecEnv"]
