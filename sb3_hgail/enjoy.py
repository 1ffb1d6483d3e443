"""
rl-zoo3's ``enjoy`` with HierGAIL registered as ``--algo hgail``: replay a trained agent and print its
success rate and returns.

    python -m sb3_hgail.enjoy --algo hgail --env MountainToyCar-v1 -f logs --no-render -n 5000

For HierGAIL, ``-f`` defaults to ``logs`` (where ``python -m sb3_hgail.train`` writes) instead of the zoo's
``rl-trained-agents``. The sub-task latent is carried from step to step as ``predict``'s ``state``, as rl-zoo3
does for recurrent policies; it is drawn afresh at each episode start. Acting is deterministic unless
``--stochastic`` is given. See docs/zoo.md.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from sb3_hgail.zoo import enjoy_argv, register


def main(argv: Sequence[str] | None = None) -> None:
    """
    Run rl-zoo3's ``enjoy()`` on ``argv`` (default: the process's command line).

    :param argv: rl-zoo3 enjoy's arguments, without the program name
    """
    import rl_zoo3.enjoy

    register()
    argv = enjoy_argv(sys.argv[1:] if argv is None else argv)
    # rl-zoo3's enjoy() reads sys.argv itself; swap it in for the call only.
    saved, sys.argv = sys.argv, ["python -m sb3_hgail.enjoy", *argv]
    try:
        rl_zoo3.enjoy.enjoy()
    finally:
        sys.argv = saved


if __name__ == "__main__":
    main()
