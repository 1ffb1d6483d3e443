# HierGAIL hyperparameters in rl-zoo's format. `python -m sb3_hgail.benchmark` reads them too.
MountainToyCar-v1:
  n_timesteps: !!float 5e5
  policy: 'MlpPolicy'
  n_envs: 8
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  latent_dim: 1
  mi_coef: 0.1
  kl_limit: 2.0
  transition_steps: 5
  pretrain_epochs: 50
  pretrain_kl_coef: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"

MountainToyCarContinuous-v1:
  n_timesteps: !!float 5e5
  policy: 'MlpPolicy'
  n_envs: 8
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  latent_dim: 1
  mi_coef: 0.1
  kl_limit: 2.0
  transition_steps: 5
  pretrain_epochs: 50
  pretrain_kl_coef: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"
