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

from sb3_hgail.zoo import zoo_main

main = zoo_main("enjoy")

if __name__ == "__main__":
    main()
