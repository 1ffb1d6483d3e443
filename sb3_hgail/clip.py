"""
Render one episode of a HierGAIL agent offscreen, with its sub-task latent drawn beside it, as a GIF.

    python -m sb3_hgail.clip results/models/FetchPickAndPlaceFlat-v1-hgail-seed0.zip --env FetchPickAndPlaceFlat-v1

MuJoCo renders without a screen through EGL (the default here) or OSMesa: set ``MUJOCO_GL=osmesa`` to choose it.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

import numpy as np


def write_clip(model: Any, env_id: str, path: str | Path, seed: int = 0, fps: int = 10) -> dict[str, Any]:
    """Write the GIF of one episode: the rendered scene on the left, the latent up to that step on the right."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    from sb3_hgail.envs.fetch import PHASES
    from sb3_hgail.plot_latent import latent_episode

    os.environ.setdefault("MUJOCO_GL", "egl")  # read when the first offscreen context is made
    episode = latent_episode(model, env_id, seed, frame_size=320)
    latents, steps = episode["latent"], np.arange(len(episode["latent"]))
    images = []
    for t, frame in enumerate(episode["frames"][1:]):
        fig, (scene, plot) = plt.subplots(1, 2, figsize=(8, 3.6), gridspec_kw={"width_ratios": [1, 1.3]})
        scene.imshow(frame)
        scene.axis("off")
        phase = int(episode["phase"][t]) if np.isfinite(episode["phase"][t]) else -1
        scene.set_title(f"step {t + 1}, phase: {PHASES[phase] if 0 <= phase < len(PHASES) else '?'}", fontsize=9)
        plot.plot(steps[: t + 1], latents[: t + 1])
        plot.set_xlim(0, len(steps))
        plot.set_ylim(latents.min() - 0.1, latents.max() + 0.1)
        plot.set_xlabel("step")
        plot.set_ylabel("sub-task latent c_t")
        fig.tight_layout()
        fig.canvas.draw()
        images.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3]))
        plt.close(fig)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    images[0].save(path, save_all=True, append_images=images[1:], duration=1000 // fps, loop=0)
    return episode


def main(argv: list[str] | None = None) -> None:
    from sb3_hgail import HierGAIL
    from sb3_hgail.demos.experts import saved_statistics

    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.clip", description=__doc__.split("\n\n")[0])
    parser.add_argument("model", type=Path, help="a saved HierGAIL zip")
    parser.add_argument("--env", required=True, help="env id to run the episode in (it must render rgb_array)")
    parser.add_argument("--out", type=Path, default=Path("clip.gif"))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    # A model trained under VecNormalize acts through the statistics saved beside it.
    model = HierGAIL.load(args.model, env=saved_statistics(args.model, args.env))
    episode = write_clip(model, args.env, args.out, args.seed)
    print(f"wrote {args.out}: {len(episode['latent'])} steps, success {bool(episode['success_standard'])}")


if __name__ == "__main__":
    main()
