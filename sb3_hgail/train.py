"""
rl-zoo3's ``train`` with HierGAIL registered as ``--algo hgail`` (the zoo's own algorithms stay available).

    python -m sb3_hgail.train --algo hgail --env MountainToyCar-v1 -f logs -tb runs --seed 0

Every rl-zoo3 flag works as in the zoo (``-n``, ``--eval-freq``, ``--save-freq``, ``-params``, ``-optimize``,
``--storage``, ...). For HierGAIL, ``--conf-file`` defaults to the repository's ``zoo_configs/hgail.yml``, and
``--gym-packages sb3_hgail`` is not needed. Runs go to rl-zoo's ``<log folder>/hgail/<env>_<n>/``. See docs/zoo.md.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from sb3_hgail.zoo import register, train_argv


def main(argv: Sequence[str] | None = None) -> None:
    """
    Run rl-zoo3's ``train()`` on ``argv`` (default: the process's command line).

    :param argv: rl-zoo3 train's arguments, without the program name
    """
    import rl_zoo3.train

    register()
    argv = train_argv(sys.argv[1:] if argv is None else argv)
    # rl-zoo3's train() reads sys.argv itself; swap it in for the call only.
    saved, sys.argv = sys.argv, ["python -m sb3_hgail.train", *argv]
    try:
        rl_zoo3.train.train()
    finally:
        sys.argv = saved


if __name__ == "__main__":
    main()
