# Every target creates or reuses the local virtual environment .venv by itself.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: install demo test test-slow lint format demos wheel benchmark clean

install: $(STAMP)

# Reinstalls only when the package metadata changes.
$(STAMP): setup.cfg pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet torch==2.13.0
	$(PY) -m pip install --quiet -e '.[tests,zoo]'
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
benchmark: $(STAMP)
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 2 --method hgail gail --ppo --workers 2 --tag=-cost
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 2 --method hgail gail --ppo --workers 2 --tag=-cost
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --method hgail bc gail cvae cvae_t2m --ppo
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --method hgail bc gail cvae cvae_t2m --ppo
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --tag=-no-bottleneck --hyperparams '{"kl_limit": 1e9}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --tag=-no-bottleneck --hyperparams '{"kl_limit": 1e9}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --tag=-from-scratch --hyperparams '{"pretrain_epochs": 0}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --tag=-from-scratch --hyperparams '{"pretrain_epochs": 0}'
	$(PY) -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3 --timesteps 5e5 --tag=-500k
	$(PY) -m sb3_hgail.benchmark --task MountainToyCarContinuous-v1 --seeds 3 --timesteps 5e5 --tag=-500k
	$(PY) -m sb3_hgail.results_table results
