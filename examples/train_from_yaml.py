"""
Train HierGAIL from an rl-zoo yaml config with the zoo's own experiment manager, then replay it with the zoo's enjoy.

The same as the two command lines it prints::

    python -m sb3_hgail.train --algo hgail --env MountainToyCar-v1 --conf-file my.yml -f logs -tb runs ...
    python -m sb3_hgail.enjoy --algo hgail --env MountainToyCar-v1 -f logs --no-render ...

It writes its own config, ``my.yml``: the repository's toy-car entry with one value changed, as one would tune
it. Leave ``--conf-file`` out to train from ``zoo_configs/hgail.yml`` itself.

    python examples/train_from_yaml.py                     # a smoke run, well under a minute
    python examples/train_from_yaml.py --timesteps 300000  # the config's own budget
"""

import argparse
import shlex
from pathlib import Path

import yaml

from sb3_hgail.enjoy import main as enjoy
from sb3_hgail.train import main as train
from sb3_hgail.zoo import DEFAULT_CONFIG

SMOKE_TIMESTEPS = 4_096
ENV_ID = "MountainToyCar-v1"

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("--timesteps", type=int, default=SMOKE_TIMESTEPS, help="training budget (the config has 3e5)")
parser.add_argument("--out", type=Path, default=Path("runs/train_from_yaml"), help="folder for everything written")
args = parser.parse_args()

entry = yaml.safe_load(DEFAULT_CONFIG.read_text())[ENV_ID]
entry["mi_coef"] = 0.2  # any HierGAIL or PPO argument can be set here, as can rl-zoo's own keys
args.out.mkdir(parents=True, exist_ok=True)
config = args.out / "my.yml"
config.write_text(yaml.safe_dump({ENV_ID: entry}, sort_keys=False))

train_args = ["--algo", "hgail", "--env", ENV_ID, "--conf-file", str(config), "-f", str(args.out / "logs"),
              "-tb", str(args.out / "tb"), "-n", str(args.timesteps), "--seed", "0", "--num-threads", "1",
              "--eval-freq", str(max(args.timesteps // 4, 1)), "--eval-episodes", "5", "--verbose", "0"]  # fmt: skip
print("python -m sb3_hgail.train", shlex.join(train_args))
train(train_args)

enjoy_args = ["--algo", "hgail", "--env", ENV_ID, "-f", str(args.out / "logs"), "--no-render", "-n", "2000",
              "--num-threads", "1"]  # fmt: skip
print("python -m sb3_hgail.enjoy", shlex.join(enjoy_args))
enjoy(enjoy_args)
