"""
rl-zoo3's ``train`` with HierGAIL registered as ``--algo hgail`` (the zoo's own algorithms stay available).

    python -m sb3_hgail.train --algo hgail --env MountainToyCar-v1 -f logs -tb runs --seed 0

Every rl-zoo3 flag works as in the zoo (``-n``, ``--eval-freq``, ``--save-freq``, ``-params``, ``-optimize``,
``--storage``, ...). For HierGAIL, ``--conf-file`` defaults to the repository's ``zoo_configs/hgail.yml``, and
``--gym-packages sb3_hgail`` is not needed. Runs go to rl-zoo's ``<log folder>/hgail/<env>_<n>/``. See docs/zoo.md.
"""

from __future__ import annotations

from sb3_hgail.zoo import zoo_main

main = zoo_main("train")

if __name__ == "__main__":
    main()
