"""
Read a HierGAIL run's tensorboard logs with tensorboard's ``EventAccumulator``: the scalars, the sub-task latent
images of :class:`~sb3_hgail.callbacks.LatentImageCallback` and the hyperparameters of
:class:`~sb3_hgail.callbacks.HParamCallback`.

    python examples/read_tensorboard.py                          # makes a small run first (well under a minute)
    python examples/read_tensorboard.py runs/MountainToyCar-v1   # or reads the runs below any folder
"""

import argparse
from pathlib import Path

from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
from tensorboard.plugins.hparams import plugin_data_pb2

SMOKE_TIMESTEPS = 4_096
KEYS = ("rollout/ep_rew_mean", "rollout/learned_reward_mean", "train/disc_loss", "train/transition_kl", "train/beta")


def small_run(folder: Path) -> None:
    import torch as th

    from sb3_hgail import HierGAIL
    from sb3_hgail.callbacks import HParamCallback, LatentImageCallback

    th.set_num_threads(1)
    model = HierGAIL("MlpPolicy", "MountainToyCar-v1", n_steps=256, seed=0, tensorboard_log=str(folder))
    model.learn(SMOKE_TIMESTEPS, callback=[LatentImageCallback(every_n_rollouts=1), HParamCallback()])


def hyperparameters(events: EventAccumulator) -> dict[str, object]:
    """The values logged by HParamCallback (tensorboard's hparams plugin keeps them in the session start info)."""
    content = events.PluginTagToContent("hparams").get("_hparams_/session_start_info")
    if content is None:
        return {}
    info = plugin_data_pb2.HParamsPluginData.FromString(content).session_start_info
    return {name: getattr(value, value.WhichOneof("kind")) for name, value in info.hparams.items()}


parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("logdir", type=Path, nargs="?", help="a folder with event files below it (default: make a small run)")
args = parser.parse_args()
logdir = args.logdir
if logdir is None:
    logdir = Path("runs/read_tensorboard")
    small_run(logdir)

for event_file in sorted(logdir.rglob("events.out.tfevents.*")):
    # size_guidance 0 keeps every image and scalar instead of a sample of them.
    events = EventAccumulator(str(event_file), size_guidance={"images": 0, "scalars": 0})
    events.Reload()
    tags = events.Tags()
    print(f"{event_file.parent}: {len(tags['scalars'])} scalar tags, images {tags['images']}")
    for key in KEYS:
        if key in tags["scalars"]:
            last = events.Scalars(key)[-1]
            print(f"  {key} = {last.value:.4g} at step {last.step}")
    for key in tags["images"]:
        images = events.Images(key)
        png = event_file.parent / f"{key.replace('/', '_')}_{images[-1].step}.png"
        png.write_bytes(images[-1].encoded_image_string)
        print(f"  {key}: {len(images)} images at steps {[i.step for i in images]}, the last written to {png}")
    hparams = hyperparameters(events)
    if hparams:
        print(f"  hyperparameters: {hparams}")
