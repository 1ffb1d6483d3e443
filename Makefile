# Every target creates or reuses the local virtual environment .venv by itself.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: install demo test test-slow lint format demos wheel benchmark benchmark-fetch benchmark-mujoco benchmark-reliability clean

install: $(STAMP)

# Reinstalls only when the package metadata changes.
$(STAMP): setup.cfg pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet torch==2.13.0
	$(PY) -m pip install --quiet -e '.[tests,zoo,minari]'
	# imitation 1.0.1 pins gymnasium~=0.29 and stable-baselines3~=2.2; see README, "Why imitation is installed without its pins".
	$(PY) -m pip install --quiet --no-deps imitation==1.0.1
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m sb3_hgail.demo

test: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .
	$(PY) -m pytest -n 2 -q

test-slow: $(STAMP)
	$(PY) -m pytest -q -m slow

lint: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

format: $(STAMP)
	$(PY) -m ruff check --fix .
	$(PY) -m ruff format .

demos: $(STAMP)
	$(PY) -m sb3_hgail.demos

# dist/sb3_hgail-<version>-py3-none-any.whl, with demos/ and zoo_configs/ inside (see README, "From a wheel").
wheel: $(STAMP)
	$(PY) -m pip wheel --no-deps -w dist .

clean:
	rm -rf $(VENV) *.egg-info .pytest_cache .ruff_cache build dist

# The committed results in results/ were made by these commands (about 1.5 hours on 2 cores; see docs/benchmarks.md).
# The continuous car's zoo entry took beta_lr 0.1 after most of its runs: those pin the 0.01 they ran at, which is
# the constructor's default and the discrete car's then (no-bottleneck needs no pin: there beta stays 0). Later it
# took the setting on lean T: the runs made before then pin what they ran at, the entry's old chain and T's full
# updates (V1_CHAIN, V1_T: the constructor's defaults, and the discrete car's then, where a loop runs both cars).
V1_CHAIN := "initial_latent": "uniform", "label_tau": 1.0, "transition_horizon": 1
V1_T := "transition_steps": 5, "transition_batch_size": null, "pretrain_transition_steps": 1000
# The discrete car's zoo entry took the spread (SPREAD, below) after all of its other runs: each of those pins what it
# ran at, the constructor's defaults, first among its hyperparameters so that its own keys override them (D_OLD; in
# double quotes D_OLD_QUOTED). Then it took the spread on lean T (LEAN_T, below): the runs before, the spread's among
# them, pin T's full updates too (V1_T, in D_OLD).
D_OLD := "label_tau": 1.0, "transition_horizon": 1, "beta_lr": 0.01, "latent_temperature": 1.0, "pretrain_transition_horizon": null, $(V1_T)
D_OLD_QUOTED := \"label_tau\": 1.0, \"transition_horizon\": 1, \"beta_lr\": 0.01, \"latent_temperature\": 1.0, \"pretrain_transition_horizon\": null, \"transition_steps\": 5, \"transition_batch_size\": null, \"pretrain_transition_steps\": 1000
# The continuous car's setting (its zoo entry now, with lean T): c_{-1} = 0, slow labels, the 8-step chain.
SETTING := "label_tau": 0.05, "transition_horizon": 8, "beta_lr": 0.1, "initial_latent": "zero"
# The discrete car's best shipped-set setting before the cooler draws (latent_temperature): the slow labels, T along 4
# steps of its own mean chain, the faster dual step.
CHAIN_4 := "label_tau": 0.05, "transition_horizon": 4, "beta_lr": 0.1
# The discrete car's setting with T pre-trained along 16 steps of its chain, the 0.03 labels and the rollouts' latents
# drawn at half T's noise in four envs and a tenth of it in the other four.
SPREAD := "label_tau": 0.03, "transition_horizon": 4, "beta_lr": 0.1, "latent_temperature": [0.5, 0.5, 0.5, 0.5, 0.1, 0.1, 0.1, 0.1], "pretrain_transition_horizon": 16
# More envs near T's mean chain: four at half T's noise, two at a tenth of it and two at a twentieth.
TEMP_4 := "latent_temperature": [0.5, 0.5, 0.1, 0.05]
# T reading its own mean of the step before, with the slow labels (the discrete car's probes).
MEAN_CARRY := "previous_latent": "mean", "label_tau": 0.05
benchmark: $(STAMP)
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --hyperparams '{$(D_OLD)}' --seeds 2 --timesteps 1e6 --method hgail gail --ppo --workers 2 --tag=-cost
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 2 --method hgail gail --ppo --workers 2 --tag=-cost \
	  --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.01}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --hyperparams '{$(D_OLD)}' --seeds 3 --timesteps 1e6 --method hgail bc gail cvae cvae_t2m --ppo
	# Its HierGAIL, CVAE and CVAE+T2M rows ran again at the entry's setting on lean T (benchmark run, then merge).
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --method hgail bc gail cvae cvae_t2m --ppo --workers 1
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --timesteps 1e6 --tag=-no-bottleneck --hyperparams '{$(D_OLD), "kl_limit": 1e9}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --tag=-no-bottleneck --hyperparams '{$(V1_CHAIN), $(V1_T), "kl_limit": 1e9}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --timesteps 1e6 --tag=-from-scratch --hyperparams '{$(D_OLD), "pretrain_epochs": 0}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --tag=-from-scratch \
	  --hyperparams '{$(V1_CHAIN), $(V1_T), "pretrain_epochs": 0, "beta_lr": 0.01}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --hyperparams '{$(D_OLD)}' --seeds 3 --timesteps 5e5 --tag=-500k
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --timesteps 5e5 --tag=-500k --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.01}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --method hgail --workers 2 \
	  --tag=-label-tau-0.05-chain-8-beta-lr-0.1-zero-start \
	  --hyperparams '{$(V1_T), $(SETTING)}'
	# Seeds 3 to 9 of this one ran as benchmark run --seed S, then benchmark merge.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 10 --method hgail --workers 2 \
	  --tag=-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-t --hyperparams \
	  '{$(SETTING), $(LEAN_T)}'
	$(MAKE) benchmark-reliability
	$(MAKE) benchmark-fetch
	$(MAKE) benchmark-mujoco
	$(PY) -m sb3_hgail.results_table results

# Reliability: 10 seeds at 300k steps on each car and each of its demonstration sets, one run at a time, then
# D, Q and T of the discrete car's dipping seeds, then HierGAIL's cost over PPO's at 300k, side by side with
# nothing else running (docs/benchmarks.md, "Reliability").
RELIABILITY := $(PY) -m sb3_hgail.benchmark --seeds 10 --timesteps 3e5 --workers 1 --method hgail
COST_PAIR := $(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2
# The lean schedules: T 2 steps a rollout on 1024 demonstration steps and 300 after the CVAE (LEAN_T); Q 2 epochs and
# D 1 on minibatches of 512 and the CVAE 20 epochs (LEAN_DQ); both (LEAN; LEAN_Q1: Q 1 epoch).
LEAN_T := "transition_steps": 2, "transition_batch_size": 1024, "pretrain_transition_steps": 300
LEAN_DQ := "posterior_epochs": 2, "aux_batch_size": 512, "pretrain_epochs": 20
LEAN := $(LEAN_T), $(LEAN_DQ)
LEAN_Q1 := $(LEAN_T), "posterior_epochs": 1, "aux_batch_size": 512, "pretrain_epochs": 20
# Past lean T: one T step a rollout and 100 after the CVAE (LEAN_T1); lean T with the CVAE at 20 epochs and T's
# 100 steps after it (LEAN_TP).
LEAN_T1 := "transition_steps": 1, "transition_batch_size": 1024, "pretrain_transition_steps": 100
LEAN_TP := "transition_steps": 2, "transition_batch_size": 1024, "pretrain_transition_steps": 100, "pretrain_epochs": 20
benchmark-reliability: $(STAMP)
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.01}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-beta-lr-0.1 --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.1}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-weak \
	  --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.01, "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-weak-beta-lr-0.1 \
	  --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.1, "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	$(RELIABILITY) --task MountainToyCar-v1 --hyperparams '{$(D_OLD)}' --tag=-300k
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-weak --hyperparams '{$(D_OLD), "demonstrations": "demos/weak/MountainToyCar-v1"}'
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-floor-0.05 --hyperparams '{$(D_OLD), "transition_std_floor": 0.05, "kl_limit": 3.0}'
	for task in MountainToyCar-v1 MountainToyCarContinuous-v1; do \
	  $(RELIABILITY) --task $$task --tag=-300k-mean-carry --hyperparams '{$(D_OLD), $(V1_CHAIN), $(V1_T), "previous_latent": "mean", "beta_lr": 0.01}' || exit 1; \
	done
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-label-tau-0.05 --hyperparams '{$(D_OLD), "label_tau": 0.05}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-label-tau-0.05-beta-lr-0.1 \
	  --hyperparams '{$(V1_T), "initial_latent": "uniform", "transition_horizon": 1, "label_tau": 0.05, "beta_lr": 0.1}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05 --hyperparams '{$(V1_T), "initial_latent": "uniform", "transition_horizon": 1, "label_tau": 0.05, "beta_lr": 0.01}'
	for seed in 5 7; do \
	  $(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-label-tau-0.05-hgail-seed$$seed.zip \
	    --env MountainToyCar-v1 --episodes 100 --out results/diagnose/MountainToyCar-v1-300k-label-tau-0.05-hgail-seed$$seed.json || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 2 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-sampled-labels --hyperparams '{$(D_OLD), "transition_labels": "sample"}'
	for seed in 1 2 4 7 8; do \
	  $(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-hgail-seed$$seed.zip --env MountainToyCar-v1 \
	    --episodes 100 --out results/diagnose/MountainToyCar-v1-300k-hgail-seed$$seed.json || exit 1; \
	done
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-tbatch-1024 --hyperparams '{$(D_OLD), "transition_batch_size": 1024}'
	# Stopped after 4 seeds, then merged: benchmark merge --task MountainToyCarContinuous-v1 --tag=-300k-tbatch-1024.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 4 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-tbatch-1024 --hyperparams '{$(V1_CHAIN), "transition_steps": 5, "pretrain_transition_steps": 1000, "transition_batch_size": 1024, "beta_lr": 0.01}'
	for task in MountainToyCar-v1 MountainToyCarContinuous-v1; do \
	  $(RELIABILITY) --task $$task --tag=-300k-tbatch-1024-beta-lr-0.1 \
	    --hyperparams '{$(D_OLD), $(V1_CHAIN), "transition_steps": 5, "pretrain_transition_steps": 1000, "transition_batch_size": 1024, "beta_lr": 0.1}' && \
	  $(RELIABILITY) --task $$task --tag=-300k-weak-tbatch-1024-beta-lr-0.1 \
	    --hyperparams '{$(D_OLD), $(V1_CHAIN), "transition_steps": 5, "pretrain_transition_steps": 1000, "transition_batch_size": 1024, "beta_lr": 0.1, "demonstrations": "demos/weak/'$$task'"}' || exit 1; \
	done
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-weak-tbatch-1024 \
	  --hyperparams '{$(D_OLD), "transition_batch_size": 1024, "demonstrations": "demos/weak/MountainToyCar-v1"}'
	$(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-weak-tbatch-1024-beta-lr-0.1-hgail-seed8.zip \
	  --env MountainToyCar-v1 --episodes 100 --out results/diagnose/MountainToyCar-v1-300k-weak-tbatch-1024-beta-lr-0.1-hgail-seed8.json
	# T unrolled over its own mean chain, with the slow labels; then the mean chain's agreement with T's labels.
	# The horizon-N runs below ran at commit b6ca9c4, where the chain's loss replaced eq. (5)'s past each window's
	# first step, on windows drawn at random; transition_horizon now adds the chain's term beside eq. (5)'s (below).
	for horizon in 8 4; do \
	  $(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-label-tau-0.05-horizon-$$horizon-beta-lr-0.1 \
	    --hyperparams "{$(D_OLD_QUOTED), \"label_tau\": 0.05, \"transition_horizon\": $$horizon, \"beta_lr\": 0.1}" || exit 1; \
	done
	# Stopped after 4 seeds, then merged: benchmark merge --task MountainToyCar-v1 --tag=-300k-weak-label-tau-0.05-horizon-8-beta-lr-0.1.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 4 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-label-tau-0.05-horizon-8-beta-lr-0.1 --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 8, "beta_lr": 0.1, "demonstrations": "demos/weak/MountainToyCar-v1"}'
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-weak-label-tau-0.05-horizon-4-beta-lr-0.1 --hyperparams \
	  '{$(D_OLD), $(CHAIN_4), "demonstrations": "demos/weak/MountainToyCar-v1"}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-label-tau-0.05-horizon-4-beta-lr-0.1 \
	  --hyperparams '{$(V1_T), "initial_latent": "uniform", $(CHAIN_4)}'
	# The same on windows tiling the full batch, at commit 6553436, stopped after 4 seeds (results/probes/):
	# --tag=-300k-label-tau-0.05-horizon-4-tiled-beta-lr-0.1, with the hyperparameters of the line above.
	# T's mean-chain term beside eq. (5)'s on every step, over tiled windows (the current transition_horizon).
	for task in MountainToyCar-v1 MountainToyCarContinuous-v1; do \
	  $(RELIABILITY) --task $$task --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1 \
	    --hyperparams '{$(D_OLD), $(V1_T), "initial_latent": "uniform", $(CHAIN_4)}' || exit 1; \
	  $(RELIABILITY) --task $$task --tag=-300k-weak-label-tau-0.05-chain-4-beta-lr-0.1 --hyperparams \
	    '{$(D_OLD), $(V1_T), "initial_latent": "uniform", $(CHAIN_4), "demonstrations": "demos/weak/'$$task'"}' || exit 1; \
	done
	for task in MountainToyCar-v1 MountainToyCarContinuous-v1; do \
	  $(RELIABILITY) --task $$task --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1 \
	    --hyperparams '{$(D_OLD), $(V1_T), "initial_latent": "uniform", "label_tau": 0.05, "transition_horizon": 8, "beta_lr": 0.1}' || exit 1; \
	done
	# D's gradient penalty on the 4-step chain, stopped after 4 and 6 seeds (results/probes/): its shipped-set line with
	# --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-gp-10 and "disc_gradient_penalty": 10.0 added, and -gp-1 with 1.0.
	# Three design choices against beta_lr 0.1 alone on the continuous car: I_c = 3 and the CVAE's KL weight at 1, stopped
	# after 7 and 6 seeds and merged (benchmark merge), and c_{-1} = 0 on both sets. Probes, in results/probes/: c_{-1} = 0
	# on the discrete car (benchmark run --seed 5 and 7 --tag=-300k-label-tau-0.05-zero-start, with "label_tau": 0.05
	# and "initial_latent": "zero"), --tag=-300k-label-tau-0.05-mean-envs-1 with "mean_latent_envs": 1 (seed 5, at commit 637c4ed), and
	# the discrete car's 4-step chain line with --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-zero-start and
	# "initial_latent": "zero" added (stopped after 3 seeds).
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 7 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-beta-lr-0.1-kl-3 --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.1, "kl_limit": 3.0}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 6 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-beta-lr-0.1-pretrain-kl-1 --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.1, "pretrain_kl_coef": 1.0}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-beta-lr-0.1-zero-start \
	  --hyperparams '{$(V1_T), "label_tau": 1.0, "transition_horizon": 1, "beta_lr": 0.1, "initial_latent": "zero"}'
	# Stopped after 5 seeds, then merged.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 5 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-beta-lr-0.1-zero-start \
	  --hyperparams '{$(V1_T), "label_tau": 1.0, "transition_horizon": 1, "beta_lr": 0.1, "initial_latent": "zero", "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	# c_{-1} = 0 with the slow labels and the 8-step chain: the continuous car's setting, on both sets.
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start \
	  --hyperparams '{$(V1_T), $(SETTING)}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start \
	  --hyperparams '{$(V1_T), $(SETTING)}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-weak-label-tau-0.05-chain-8-beta-lr-0.1-zero-start --hyperparams \
	  '{$(V1_T), $(SETTING), "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	# The setting on lean schedules (docs/benchmarks.md, "Cheaper updates"). -lean: Q one epoch, the weaker set stopped
	# after 7 seeds and merged; -lean-q2: Q's two epochs, on the discrete car's chain-4 setting stopped after 4 seeds and
	# merged; -lean-dq: LEAN_DQ alone, stopped after 5 seeds and merged. Probes with the CVAE's 50 epochs kept,
	# in results/probes/: -lean-cvae-50 (LEAN_Q1 without "pretrain_epochs", 2 seeds), -lean-q2-cvae-50 (LEAN without it, 4).
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean --hyperparams \
	  '{$(SETTING), $(LEAN_Q1)}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 7 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean --hyperparams \
	  '{$(SETTING), $(LEAN_Q1), "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-q2 --hyperparams \
	  '{$(SETTING), $(LEAN)}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-weak-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-q2 --hyperparams \
	  '{$(SETTING), $(LEAN), "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 4 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-lean-q2 \
	  --hyperparams '{$(D_OLD), $(CHAIN_4), $(LEAN)}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 5 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-dq --hyperparams \
	  '{$(V1_T), $(SETTING), $(LEAN_DQ)}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-t --hyperparams \
	  '{$(SETTING), $(LEAN_T)}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-weak-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-t --hyperparams \
	  '{$(SETTING), $(LEAN_T), "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-lean-t \
	  --hyperparams '{$(D_OLD), $(CHAIN_4), $(LEAN_T)}'
	# Lean T with the pre-training cut as well (the CVAE 20 epochs, T 100 steps after it), stopped after 5 seeds, merged.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 5 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-tp --hyperparams \
	  '{$(SETTING), $(LEAN_TP)}'
	# T one step a rollout on 1024 demonstration steps and 100 after the CVAE, the CVAE's 50 epochs kept; both sets.
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-t1 --hyperparams \
	  '{$(SETTING), $(LEAN_T1)}'
	$(RELIABILITY) --task MountainToyCarContinuous-v1 --tag=-300k-weak-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-t1 --hyperparams \
	  '{$(SETTING), $(LEAN_T1), "demonstrations": "demos/weak/MountainToyCarContinuous-v1"}'
	# The discrete car's 4-step chain with D's input noise (the authors' code's 0.01 on the discrete car, here 0.1) and with
	# lambda_1 at half the entry's (5 seeds); the first stopped after 6 seeds and merged.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 6 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-d-noise-0.1 \
	  --hyperparams '{$(D_OLD), $(CHAIN_4), "disc_input_noise": 0.1}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 5 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-mi-0.05 \
	  --hyperparams '{$(D_OLD), $(CHAIN_4), "mi_coef": 0.05}'
	# A 2-step chain on the two seeds that label_tau 0.05 alone ends at 0.00.
	for seed in 5 7; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-2 --hyperparams '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 2}' || exit 1; \
	done
	$(PY) -m sb3_hgail.log_means results/MountainToyCar-v1-300k-label-tau-0.05-chain-4-beta-lr-0.1.json \
	  results/MountainToyCar-v1-300k-label-tau-0.05-chain-4-beta-lr-0.1-mi-0.05.json --from 2e5 \
	  --out results/logs/MountainToyCar-v1-300k-chain-4-late.json
	# The discrete car's weaker PPO set, which covers every start (docs/demos.md): the 4-step chain, stopped after 4
	# seeds and merged, and the zoo entry as it is.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 4 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1 --hyperparams \
	  '{$(D_OLD), $(CHAIN_4), "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 5 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-ppo --hyperparams '{$(D_OLD), "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	# Longer chains on it: 8 steps (3 seeds) and 16 (seeds 3 to 9 ran as benchmark run --seed S, then benchmark merge).
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-ppo-label-tau-0.05-chain-8-beta-lr-0.1 --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 8, "beta_lr": 0.1, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-weak-ppo-label-tau-0.05-chain-16-beta-lr-0.1 --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	# The 16-step chain on the shipped set (stopped after 4 seeds, merged) and on the DQN's weaker set (3 seeds).
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 4 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05-chain-16-beta-lr-0.1 --hyperparams '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-label-tau-0.05-chain-16-beta-lr-0.1 --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "demonstrations": "demos/weak/MountainToyCar-v1"}'
	# On the shipped set: the 16-step chain's term at half weight (4 seeds); the 4-step chain with PPO's learning rate
	# falling linearly to 0 (seeds 3, 1 and 0, then stopped; benchmark run, then merge).
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 4 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-label-tau-0.05-chain-16-coef-0.5-beta-lr-0.1 \
	  --hyperparams '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "transition_chain_coef": 0.5, "beta_lr": 0.1}'
	for seed in 3 1 0; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-lin-lr --hyperparams '{$(D_OLD), $(CHAIN_4), "learning_rate": "lin_3e-4"}' || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-lin-lr
	# T's labels from slower copies of Q, on the 4-step chain (label_tau 0.01 and 0.02, seeds 3, 1, 0) and on the 16-step
	# one (0.01, seeds 3, 1), stopped and merged; the diagnosis of the first one's seed 1.
	for tau in 0.01 0.02; do for seed in 3 1 0; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-$$tau-chain-4-beta-lr-0.1 \
	    --hyperparams '{$(D_OLD), "label_tau": '$$tau', "transition_horizon": 4, "beta_lr": 0.1}' || exit 1; \
	done; done
	for seed in 3 1; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.01-chain-16-beta-lr-0.1 --hyperparams '{$(D_OLD), "label_tau": 0.01, "transition_horizon": 16, "beta_lr": 0.1}' || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.01-chain-4-beta-lr-0.1
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.02-chain-4-beta-lr-0.1
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.01-chain-16-beta-lr-0.1
	$(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-label-tau-0.01-chain-4-beta-lr-0.1-hgail-seed1.zip \
	  --env MountainToyCar-v1 --episodes 100 --out results/diagnose/MountainToyCar-v1-300k-label-tau-0.01-chain-4-beta-lr-0.1-hgail-seed1.json
	for seed in 0 1 2 3; do \
	  $(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1-hgail-seed$$seed.zip \
	    --env MountainToyCar-v1 --episodes 100 \
	    --out results/diagnose/MountainToyCar-v1-300k-weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1-hgail-seed$$seed.json || exit 1; \
	done
	$(PY) -m sb3_hgail.start_positions --env MountainToyCar-v1 demos/weak-ppo/experts/MountainToyCarFullState-v1-ppo.zip \
	  --out results/starts/MountainToyCar-v1-weak-ppo.json
	# T reading its own mean with the slow labels (MEAN_CARRY): the shipped set's 10 seeds (seeds 3 to 9 ran as benchmark
	# run --seed S, then benchmark merge), the weaker PPO set's first 2 (a 10-seed command stopped after 2, merged); then
	# on the 4- and the 16-step chain (the shipped set's seeds 1 and 3; the weaker PPO set's 0 to 4, as benchmark run,
	# merged); and the diagnoses of three of those seeds.
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-mean-carry-label-tau-0.05 --hyperparams '{$(D_OLD), $(MEAN_CARRY)}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 2 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-ppo-mean-carry-label-tau-0.05 --hyperparams '{$(D_OLD), $(MEAN_CARRY), "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	for chain in 4 16; do \
	  for seed in 1 3; do \
	    $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	      --tag=-300k-mean-carry-label-tau-0.05-chain-$$chain-beta-lr-0.1 \
	      --hyperparams '{$(D_OLD), $(MEAN_CARRY), "transition_horizon": '$$chain', "beta_lr": 0.1}' || exit 1; \
	  done; \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-mean-carry-label-tau-0.05-chain-$$chain-beta-lr-0.1 || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 5 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-ppo-mean-carry-label-tau-0.05-chain-16-beta-lr-0.1 --hyperparams \
	  '{$(D_OLD), $(MEAN_CARRY), "transition_horizon": 16, "beta_lr": 0.1, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	for run in mean-carry-label-tau-0.05-hgail-seed1 mean-carry-label-tau-0.05-hgail-seed6 mean-carry-label-tau-0.05-chain-4-beta-lr-0.1-hgail-seed3; do \
	  $(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-$$run.zip --env MountainToyCar-v1 --episodes 100 \
	    --out results/diagnose/MountainToyCar-v1-300k-$$run.json || exit 1; \
	done
	# On the 4-step chain's dipping seeds, 3 and then 1, merged: lambda_1 falling linearly to 0 (seed 3 only), lambda_1
	# at 0.2, I_c at 1 nat, the learned reward divided by its running std, and the MI reward by Q_bar (with the 0.02
	# labels as well).
	$(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 3 --timesteps 3e5 \
	  --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-mi-lin-0.1 --hyperparams '{$(D_OLD), $(CHAIN_4), "mi_coef": "lin_0.1"}'
	for seed in 3 1; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-mi-0.2 --hyperparams '{$(D_OLD), $(CHAIN_4), "mi_coef": 0.2}' || exit 1; \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-kl-1 --hyperparams '{$(D_OLD), $(CHAIN_4), "kl_limit": 1.0}' || exit 1; \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-reward-norm \
	    --hyperparams '{$(D_OLD), $(CHAIN_4), "normalize_learned_reward": true}' || exit 1; \
	done
	for seed in 3 1; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-mi-labeller --hyperparams '{$(D_OLD), $(CHAIN_4), "mi_reward_labeller": true}' || exit 1; \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.02-chain-4-beta-lr-0.1-mi-labeller \
	    --hyperparams '{$(D_OLD), "label_tau": 0.02, "transition_horizon": 4, "beta_lr": 0.1, "mi_reward_labeller": true}' || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.02-chain-4-beta-lr-0.1-mi-labeller
	for tag in mi-lin-0.1 mi-0.2 kl-1 reward-norm mi-labeller; do \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-$$tag || exit 1; \
	done
	# The weaker PPO set's 16-step chain, seed 1 (it holds, and ends at 0.82): the MI reward by Q_bar; the learned reward
	# normalised; lambda_1 annealed to 0.
	$(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 1 --timesteps 3e5 \
	  --tag=-300k-weak-ppo-label-tau-0.05-chain-16-beta-lr-0.1-mi-labeller --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "mi_reward_labeller": true, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	$(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 1 --timesteps 3e5 \
	  --tag=-300k-weak-ppo-label-tau-0.05-chain-16-beta-lr-0.1-reward-norm --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "normalize_learned_reward": true, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	$(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 1 --timesteps 3e5 \
	  --tag=-300k-weak-ppo-label-tau-0.05-chain-16-beta-lr-0.1-mi-lin-0.1 --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "mi_coef": "lin_0.1", "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	for tag in mi-labeller reward-norm mi-lin-0.1; do \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-weak-ppo-label-tau-0.05-chain-16-beta-lr-0.1-$$tag || exit 1; \
	done
	# The rollouts' latents drawn at half T's noise (latent_temperature 0.5): the 4-step chain on the shipped set (seeds 3
	# and 1 first, then the other eight; merged) and on the weaker PPO set (stopped after seed 0); the 16-step chain on
	# the weaker PPO set (10 seeds) and on the shipped set's seeds 3 and 1 (merged).
	for seed in 3 1 0 2 4 5 6 7 8 9; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5 --hyperparams '{$(D_OLD), $(CHAIN_4), "latent_temperature": 0.5}' || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --workers 1 --method hgail \
	  --tag=-300k-weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5 --hyperparams \
	  '{$(D_OLD), $(CHAIN_4), "latent_temperature": 0.5, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	$(RELIABILITY) --task MountainToyCar-v1 --tag=-300k-weak-ppo-label-tau-0.05-chain-16-beta-lr-0.1-temperature-0.5 --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "latent_temperature": 0.5, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	for seed in 3 1; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-16-beta-lr-0.1-temperature-0.5 \
	    --hyperparams '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "latent_temperature": 0.5}' || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-label-tau-0.05-chain-16-beta-lr-0.1-temperature-0.5
	# The 8-step chain at t = 0.5 on both sets (seeds 3 and 1 of the shipped set, 1 and 0 of the weaker PPO set; merged).
	for seed in 3 1; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-8-beta-lr-0.1-temperature-0.5 \
	    --hyperparams '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 8, "beta_lr": 0.1, "latent_temperature": 0.5}' || exit 1; \
	done
	for seed in 1 0; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-ppo-label-tau-0.05-chain-8-beta-lr-0.1-temperature-0.5 --hyperparams \
	    '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 8, "beta_lr": 0.1, "latent_temperature": 0.5, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}' || exit 1; \
	done
	# t = 0.25 carrying each set's chain to the other set, one seed each.
	$(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 3 --timesteps 3e5 \
	  --tag=-300k-label-tau-0.05-chain-16-beta-lr-0.1-temperature-0.25 \
	  --hyperparams '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1, "latent_temperature": 0.25}'
	$(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 0 --timesteps 3e5 \
	  --tag=-300k-weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.25 --hyperparams \
	  '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 4, "beta_lr": 0.1, "latent_temperature": 0.25, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}'
	# The shipped set's setting at t = 0.5 on the DQN's weaker set (stopped after 6 seeds).
	for seed in 0 1 2 3 4 5; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5 --hyperparams \
	    '{$(D_OLD), $(CHAIN_4), "latent_temperature": 0.5, "demonstrations": "demos/weak/MountainToyCar-v1"}' || exit 1; \
	done
	for tag in label-tau-0.05-chain-8-beta-lr-0.1-temperature-0.5 weak-ppo-label-tau-0.05-chain-8-beta-lr-0.1-temperature-0.5 \
	  label-tau-0.05-chain-16-beta-lr-0.1-temperature-0.25 weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.25 \
	  weak-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5; do \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-$$tag || exit 1; \
	done
	# T's pre-training along 16 or 8 steps of its chain (pretrain_transition_horizon) with the 4-step chain in training,
	# then with the 0.02 labels (t = 0.5, 0.25; then the 8-step chain in training), the 0.03 labels, and the 0.05 labels
	# at t = 0.25: seed 3 of the shipped set and seed 0 of the weaker PPO set each (merged). Then more seeds of the
	# first (shipped 1 and 6, PPO set 1 to 3; stopped there), and the spread of temperatures, 10 seeds on each of the
	# three sets (the discrete car's zoo entry now; the runs give its list per env, the same draws on 8 envs).
	for run in "0.05 4 0.5 16" "0.05 4 0.5 8" "0.02 4 0.5 16" "0.02 4 0.25 16" "0.02 8 0.5 16" "0.03 4 0.5 16" \
	  "0.05 4 0.25 16"; do \
	  set -- $$run; tag=label-tau-$$1-chain-$$2-beta-lr-0.1-temperature-$$3-pretrain-chain-$$4; \
	  setting='$(V1_T), "label_tau": '$$1', "transition_horizon": '$$2', "beta_lr": 0.1, "latent_temperature": '$$3', "pretrain_transition_horizon": '$$4; \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 3 --timesteps 3e5 \
	    --tag=-300k-$$tag --hyperparams "{$$setting}" || exit 1; \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed 0 --timesteps 3e5 \
	    --tag=-300k-weak-ppo-$$tag --hyperparams "{$$setting, \"demonstrations\": \"demos/weak-ppo/MountainToyCar-v1\"}" || exit 1; \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-$$tag || exit 1; \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-weak-ppo-$$tag || exit 1; \
	done
	for seed in 1 6; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5-pretrain-chain-16 \
	    --hyperparams '{$(V1_T), $(CHAIN_4), "latent_temperature": 0.5, "pretrain_transition_horizon": 16}' || exit 1; \
	done
	for seed in 1 2 3; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5-pretrain-chain-16 --hyperparams \
	    '{$(V1_T), $(CHAIN_4), "latent_temperature": 0.5, "pretrain_transition_horizon": 16, "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}' || exit 1; \
	done
	for tag in label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5-pretrain-chain-16 \
	  weak-ppo-label-tau-0.05-chain-4-beta-lr-0.1-temperature-0.5-pretrain-chain-16; do \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-$$tag || exit 1; \
	done
	for seed in 3 1 6 0 2 4 5 7 8 9; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16 --hyperparams '{$(V1_T), $(SPREAD)}' || exit 1; \
	done
	for seed in 0 2 1 3 4 5 6 7 8 9; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-ppo-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16 \
	    --hyperparams '{$(V1_T), $(SPREAD), "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}' || exit 1; \
	done
	for seed in 0 1 2 3 4 5 6 7 8 9; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16 \
	    --hyperparams '{$(V1_T), $(SPREAD), "demonstrations": "demos/weak/MountainToyCar-v1"}' || exit 1; \
	done
	for tag in label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16 \
	  weak-ppo-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16 \
	  weak-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16; do \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-300k-$$tag || exit 1; \
	done
	$(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-label-tau-0.02-chain-4-beta-lr-0.1-temperature-0.5-pretrain-chain-16-hgail-seed3.zip \
	  --env MountainToyCar-v1 --episodes 100 \
	  --out results/diagnose/MountainToyCar-v1-300k-label-tau-0.02-chain-4-beta-lr-0.1-temperature-0.5-pretrain-chain-16-hgail-seed3.json
	for run in label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-pretrain-chain-16-hgail-seed3 \
	  label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-hgail-seed3 \
	  label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-hgail-seed2 \
	  weak-ppo-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-hgail-seed5; do \
	  $(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-$$run.zip --env MountainToyCar-v1 \
	    --episodes 100 --out results/diagnose/MountainToyCar-v1-300k-$$run.json || exit 1; \
	done
	$(PY) -m sb3_hgail.log_means results/MountainToyCarContinuous-v1-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start.json \
	  $(foreach run,lean lean-q2 lean-t lean-dq,results/MountainToyCarContinuous-v1-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-$(run).json) --from 2e5 \
	  --out results/logs/MountainToyCarContinuous-v1-300k-setting-schedules.json
	# Their cost, side by side with nothing else running, pair after pair (the -repeat-N tags measure again).
	$(COST_PAIR) --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-repeat-2 \
	  --hyperparams '{$(V1_T), $(SETTING)}'
	for tag in lean-q2 lean-q2-repeat-2 lean-q2-repeat-3 lean-q2-repeat-4; do \
	  $(COST_PAIR) --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-$$tag \
	    --hyperparams '{$(SETTING), $(LEAN)}' || exit 1; \
	done
	for tag in lean-t lean-t-repeat-2; do \
	  $(COST_PAIR) --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-$$tag \
	    --hyperparams '{$(SETTING), $(LEAN_T)}' || exit 1; \
	done
	# Lean T again (the zoo entry now), then the two cuts past it, in one hour.
	$(COST_PAIR) --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-t-repeat-3 \
	  --hyperparams '{$(SETTING), $(LEAN_T)}'
	$(COST_PAIR) --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-t1 --hyperparams \
	  '{$(SETTING), $(LEAN_T1)}'
	$(COST_PAIR) --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-lean-tp --hyperparams \
	  '{$(SETTING), $(LEAN_TP)}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-label-tau-0.05-chain-4-beta-lr-0.1-repeat-2 --hyperparams '{$(D_OLD), $(CHAIN_4)}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-label-tau-0.05-chain-4-beta-lr-0.1-lean-t \
	  --hyperparams '{$(D_OLD), $(CHAIN_4), $(LEAN_T)}'
	# The 16-step chain, then the 4-step chain again, in one hour.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-label-tau-0.05-chain-16-beta-lr-0.1 --hyperparams '{$(D_OLD), "label_tau": 0.05, "transition_horizon": 16, "beta_lr": 0.1}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-label-tau-0.05-chain-4-beta-lr-0.1-repeat-3 --hyperparams '{$(D_OLD), $(CHAIN_4)}'
	$(PY) -m sb3_hgail.cost --task MountainToyCarContinuous-v1 --timesteps 3e5 --out results/cost/lean-t \
	  --hyperparams '{$(SETTING), $(LEAN_T)}'
	# After the overhead cuts (LeanAdam, the draw, the wrapper's records, GAE once), pair after pair in three sittings; the
	# -lean-t-repeat-4, -5 and -6 pairs and the discrete car's -repeat-4 are the same commands run at commit 6ed5a10.
	for tag in lean-t-less-overhead $(foreach n,2 3 4 5 6 7,lean-t-less-overhead-repeat-$(n)); do \
	  $(COST_PAIR) --tag=-cost-300k-label-tau-0.05-chain-8-beta-lr-0.1-zero-start-$$tag \
	    --hyperparams '{$(SETTING), $(LEAN_T)}' || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-label-tau-0.05-chain-4-beta-lr-0.1-less-overhead --hyperparams '{$(D_OLD), $(CHAIN_4)}'
	# The discrete car's zoo entry then (the spread of temperatures), side by side with PPO, nothing else running.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-spread --hyperparams '{$(V1_T)}'
	# The spread's misses: more envs near T's mean chain (TEMP_4) on the three seeds that miss and the two hardest; then
	# lean T on the spread, on 10 seeds of each set (the shipped and the PPO set's runs one after the other, seed by seed),
	# the two together (stopped after 6 seeds of each), and lean T on the DQN's weaker set (two at a time).
	for seed in 0 2 3; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.5-0.1-0.05-pretrain-chain-16 --hyperparams '{$(V1_T), $(TEMP_4)}' || exit 1; \
	done
	for seed in 5 0; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-ppo-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.5-0.1-0.05-pretrain-chain-16 \
	    --hyperparams '{$(V1_T), $(TEMP_4), "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}' || exit 1; \
	done
	for seed in 0 1 2 3 4 5 6 7 8 9; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-lean-t --hyperparams '{$(LEAN_T)}' || exit 1; \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-ppo-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-lean-t \
	    --hyperparams '{$(LEAN_T), "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}' || exit 1; \
	done
	for seed in 0 5 2 1 3 4; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-ppo-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.5-0.1-0.05-pretrain-chain-16-lean-t \
	    --hyperparams '{$(TEMP_4), $(LEAN_T), "demonstrations": "demos/weak-ppo/MountainToyCar-v1"}' || exit 1; \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.5-0.1-0.05-pretrain-chain-16-lean-t \
	    --hyperparams '{$(TEMP_4), $(LEAN_T)}' || exit 1; \
	done
	for seed in 0 1 2 3 4 5 6 7 8 9; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 3e5 \
	    --tag=-300k-weak-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-lean-t \
	    --hyperparams '{$(LEAN_T), "demonstrations": "demos/weak/MountainToyCar-v1"}' || exit 1; \
	done
	for tag in $(foreach set,- -weak-ppo-,300k$(set)label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.5-0.1-0.05-pretrain-chain-16 \
	  300k$(set)label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.5-0.1-0.05-pretrain-chain-16-lean-t) \
	  $(foreach set,- -weak-ppo- -weak-,300k$(set)label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-lean-t); do \
	  $(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-$$tag || exit 1; \
	done
	# Their cost (the zoo entry now, then the spread with T's full updates, twice in turn), nothing else running.
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-spread-lean-t
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-spread-repeat-2 --hyperparams '{$(V1_T)}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-spread-lean-t-repeat-2
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	  --tag=-cost-300k-spread-repeat-3 --hyperparams '{$(V1_T)}'
	# The entry at the zoo's budget then, 1M steps, 4 seeds (they ran two at a time; then merged): it does not hold there.
	for seed in 0 1 2 3; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 1e6 \
	    --tag=-spread-lean-t || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-spread-lean-t
	# lambda_1 annealed to 0 over those 1M steps ("lin_0.1"), on the two seeds that fail there (side by side; merged).
	for seed in 2 3; do \
	  $(PY) -m sb3_hgail.benchmark run --task MountainToyCar-v1 --method hgail --seed $$seed --timesteps 1e6 \
	    --tag=-spread-lean-t-mi-lin-0.1 --hyperparams '{"mi_coef": "lin_0.1"}' || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task MountainToyCar-v1 --tag=-spread-lean-t-mi-lin-0.1
	# From which starts the DQN's weaker set's expert and its lean-T runs reach the goal.
	$(PY) -m sb3_hgail.start_positions --env MountainToyCar-v1 demos/weak/experts/MountainToyCarFullState-v1-dqn.zip \
	  $(foreach seed,0 1 2 3 4 5 6 7 8 9,\
	    results/models/MountainToyCar-v1-300k-weak-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-lean-t-hgail-seed$(seed).zip) \
	  --out results/starts/MountainToyCar-v1-weak-lean-t.json
	# Where the entry's time goes (one process, HierGAIL then PPO, nothing else running; results/cost/spread-lean-t/).
	$(PY) -m sb3_hgail.cost --task MountainToyCar-v1 --timesteps 3e5 --out results/cost/spread-lean-t
	# Where the discrete car's weaker set fails: from which starts its expert and the weaker-set runs reach the goal.
	$(PY) -m sb3_hgail.start_positions --env MountainToyCar-v1 demos/weak/experts/MountainToyCarFullState-v1-dqn.zip \
	  demos/experts/MountainToyCarFullState-v1-dqn.zip \
	  $(foreach run,label-tau-0.05-chain-4-beta-lr-0.1 tbatch-1024-beta-lr-0.1,$(foreach seed,0 1 2 3 4 5 6 7 8 9,\
	    results/models/MountainToyCar-v1-300k-weak-$(run)-hgail-seed$(seed).zip)) \
	  --out results/starts/MountainToyCar-v1-weak.json
	$(PY) -m sb3_hgail.diagnose results/models/MountainToyCarContinuous-v1-300k-label-tau-0.05-chain-4-beta-lr-0.1-hgail-seed9.zip \
	  --env MountainToyCarContinuous-v1 --episodes 100 \
	  --out results/diagnose/MountainToyCarContinuous-v1-300k-label-tau-0.05-chain-4-beta-lr-0.1-hgail-seed9.json
	$(PY) -m sb3_hgail.push_scores demos/MountainToyCarContinuous-v1 demos/weak/MountainToyCarContinuous-v1 \
	  demos/MountainToyCar-v1 demos/weak/MountainToyCar-v1 --out results/subtasks/push-scores.json
	for run in tbatch-1024-beta-lr-0.1 label-tau-0.05-horizon-8-beta-lr-0.1; do \
	  for seed in 0 1 2 3 4 5 6 7 8 9; do \
	    $(PY) -m sb3_hgail.diagnose results/models/MountainToyCar-v1-300k-$$run-hgail-seed$$seed.zip --env MountainToyCar-v1 \
	      --episodes 100 --out results/diagnose/MountainToyCar-v1-300k-$$run-hgail-seed$$seed.json || exit 1; \
	  done; \
	done
	for task in MountainToyCar-v1 MountainToyCarContinuous-v1; do \
	  $(PY) -m sb3_hgail.benchmark --task $$task --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	    --tag=-cost-300k --hyperparams '{$(D_OLD), $(V1_CHAIN), $(V1_T), "beta_lr": 0.01}' || exit 1; \
	  $(PY) -m sb3_hgail.benchmark --task $$task --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	    --tag=-cost-300k-tbatch-1024-beta-lr-0.1 \
	    --hyperparams '{$(D_OLD), $(V1_CHAIN), "transition_steps": 5, "pretrain_transition_steps": 1000, "transition_batch_size": 1024, "beta_lr": 0.1}' || exit 1; \
	  $(PY) -m sb3_hgail.benchmark --task $$task --seeds 1 --timesteps 3e5 --method hgail --ppo --workers 2 \
	    --tag=-cost-300k-label-tau-0.05-chain-4-beta-lr-0.1 \
	    --hyperparams '{$(D_OLD), $(V1_T), "initial_latent": "uniform", $(CHAIN_4)}' || exit 1; \
	done
	# Where the cost goes: the two cars' profiles side by side, as committed (results/cost/).
	$(PY) -m sb3_hgail.cost --task MountainToyCar-v1 --timesteps 3e5 --out results/cost --hyperparams '{$(D_OLD)}' & \
	$(PY) -m sb3_hgail.cost --task MountainToyCarContinuous-v1 --timesteps 3e5 --out results/cost --hyperparams '{$(V1_CHAIN), $(V1_T), "beta_lr": 0.01}'; \
	status=$$?; wait $$! && exit $$status

# FetchPickAndPlace, one (method, seed) run at a time, each with its own results file in results/runs/. HierGAIL and
# PPO checkpoint to results/checkpoints/ and the same command resumes them; spread the runs over machines as
# docs/benchmarks.md shows, then merge.
FETCH_RUN := $(PY) -m sb3_hgail.benchmark run --task FetchPickAndPlaceFlat-v1
benchmark-fetch: $(STAMP)
	for seed in 0 1 2; do \
	  $(FETCH_RUN) --method hgail --seed $$seed --checkpoint-every 51200 --hyperparams '{"save_demonstrations": false}' && \
	  $(FETCH_RUN) --method ppo --seed $$seed --checkpoint-every 51200 && \
	  $(FETCH_RUN) --method gail --seed $$seed --hyperparams '{"gail_bc_epochs": 50}' && \
	  $(FETCH_RUN) --method bc --seed $$seed && \
	  $(FETCH_RUN) --method cvae --seed $$seed && \
	  $(FETCH_RUN) --method cvae_t2m --seed $$seed || exit 1; \
	done
	$(PY) -m sb3_hgail.benchmark merge --task FetchPickAndPlaceFlat-v1
	# HierGAIL's cost over PPO's: a quarter of the budget, the two side by side with nothing else running.
	$(PY) -m sb3_hgail.benchmark --task FetchPickAndPlaceFlat-v1 --seeds 1 --method hgail --ppo --workers 2 \
	  --tag=-cost --timesteps 307200 --hyperparams '{"save_demonstrations": false}'
	for seed in 0 1 2; do \
	  $(PY) -m sb3_hgail.diagnose results/models/FetchPickAndPlaceFlat-v1-hgail-seed$$seed.zip --env FetchPickAndPlaceFlat-v1 \
	    --out results/diagnose/FetchPickAndPlaceFlat-v1-hgail-seed$$seed.json || exit 1; \
	done

# The primitive MuJoCo tasks (the paper's Table 2) that have bundled demonstrations, one (method, seed) run at a
# time as for Fetch, at the entries' budget (1M env steps for every method, half the paper's 2M). CVAE+T2M pre-trains as the toy cars do (50 epochs),
# since the entries' pretrain_epochs is 0. Then HierGAIL's cost over PPO's, side by side, at a fifth of the budget, at
# HierGAIL's measured setting (Hopper's entry holds its own; HalfCheetah's and Walker2d's is a tagged override, given to both).
MUJOCO_TASKS := Hopper-v5 HalfCheetah-v5 Walker2d-v5
# HierGAIL's measured settings (docs/benchmarks.md): Hopper with lambda_1 = 0.01, beside the grid's 0.1 (the committed
# grid rows); HalfCheetah and Walker2d pre-trained by the CVAE (the mean only), under the demonstrations' fixed state
# statistics, the critic first (HierGAIL runs there at this setting only).
MUJOCO_PRETRAIN := {"mi_coef": 0.01, "pretrain_epochs": 50, "pretrain_log_std": false, "critic_warmup_steps": 20480, "normalize": false, "normalize_states": true}
benchmark-mujoco: $(STAMP)
	for task in $(MUJOCO_TASKS); do \
	  if [ ! -f demos/$$task.manifest.json ]; then echo "$$task: no bundled demonstrations yet (docs/demos.md), skipped"; continue; fi; \
	  grid=; if [ $$task = Hopper-v5 ]; then grid='{"mi_coef": 0.1}'; fi; \
	  for seed in 0 1 2; do \
	    if [ -n "$$grid" ]; then \
	      $(PY) -m sb3_hgail.benchmark run --task $$task --method hgail --seed $$seed --checkpoint-every 102400 \
	        --hyperparams "$$grid" || exit 1; \
	    fi; \
	    $(PY) -m sb3_hgail.benchmark run --task $$task --method gail --seed $$seed --checkpoint-every 102400 && \
	    $(PY) -m sb3_hgail.benchmark run --task $$task --method bc --seed $$seed && \
	    $(PY) -m sb3_hgail.benchmark run --task $$task --method cvae_t2m --seed $$seed \
	      --hyperparams '{"pretrain_epochs": 50}' || exit 1; \
	  done; \
	  $(PY) -m sb3_hgail.benchmark merge --task $$task || exit 1; \
	  case $$task in \
	    Hopper-v5) tag=-mi-0.01; measured='{"mi_coef": 0.01}'; cost=;; \
	    HalfCheetah-v5 | Walker2d-v5) tag=-pretrain; measured='$(MUJOCO_PRETRAIN)'; cost=$$measured;; \
	    *) tag=; cost=;; \
	  esac; \
	  if [ -n "$$tag" ]; then \
	    for seed in 0 1 2; do \
	      $(PY) -m sb3_hgail.benchmark run --task $$task --method hgail --seed $$seed --tag=$$tag \
	        --checkpoint-every 102400 --hyperparams "$$measured" || exit 1; \
	    done; \
	    $(PY) -m sb3_hgail.benchmark merge --task $$task --tag=$$tag || exit 1; \
	  fi; \
	  $(PY) -m sb3_hgail.benchmark --task $$task --seeds 1 --method hgail --ppo --workers 2 --tag=$${cost:+$$tag}-cost \
	    --timesteps 204800 $${cost:+--hyperparams "$$cost"} || exit 1; \
	done
