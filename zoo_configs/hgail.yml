# HierGAIL hyperparameters in rl-zoo's format. `python -m sb3_hgail.benchmark` reads them too.
#
#   python -m sb3_hgail.train --algo hgail --env MountainToyCar-v1    (this file is the default --conf-file)
#
# Keys other than rl-zoo's own (n_timesteps, policy, n_envs, normalize, env_wrapper, callback, ...) go to
# HierGAIL's constructor. `demonstrations: null` takes the demonstrations bundled for the env id (the two toy
# cars, Fetch, HalfCheetah, Hopper and Walker2d); point an entry elsewhere with `-params demonstrations:"'/path/to/demos'"`
# (a folder written by imitation.data.serialize.save, docs/demos.md). See docs/zoo.md.
MountainToyCar-v1:
  # 300k, the budget that the reliability runs hold at: at 1M steps this setting's training success drifts down on 4
  # of 4 seeds (3 after about 300k), and 2 of them end at success 0.28 and 0.39 (docs/benchmarks.md, "The spread on
  # lean T").
  n_timesteps: !!float 3e5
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
  # The setting that the reliability runs support (docs/benchmarks.md, "Reliability"): T's labels from a slow copy of
  # Q, T fitted along 4 steps of its own mean chain beside eq. (5) and pre-trained along 16, the faster dual step,
  # the training rollouts' latents drawn at half T's noise in the first half of the envs and a tenth of it in the
  # other half, so that the policy also trains on latents close to T's mean chain, which deterministic acting follows,
  # and T's lean updates (2 steps a rollout on 1024 demonstration steps, 300 after the CVAE). 10 seeds at 300k per
  # demonstration set: all 10 at success 0.98 or more and holding on the shipped set and the weaker PPO expert's,
  # 6 of 10 (9 holding) on the weaker DQN expert's (which fails from the lowest starts), at sub-task accuracy 0.58,
  # 0.63 and 0.77: on the shipped set the latent follows the sub-task less than with T's full updates (0.66). See the
  # docs for each seed.
  label_tau: 0.03
  transition_horizon: 4
  pretrain_transition_horizon: 16
  beta_lr: 0.1
  latent_temperature: [0.5, 0.1]
  transition_steps: 2
  transition_batch_size: 1024
  pretrain_epochs: 50
  pretrain_transition_steps: 300
  pretrain_kl_coef: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"
  # Added for the zoo commands; none of these changes what is trained.
  normalize: false
  env_wrapper: null
  demonstrations: null
  callback:
    - sb3_hgail.callbacks.LatentImageCallback:
        every_n_rollouts: 10
    - sb3_hgail.callbacks.HParamCallback

MountainToyCarContinuous-v1:
  n_timesteps: !!float 1e6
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
  # alpha_beta ten times the constructor's: here the bottleneck binds, and at 0.01 beta integrates a long excess of KL
  # and overshoots; on 10 seeds at 300k per demonstration set, 20 of 20 end at success 1.00 against 17 of 20
  # (docs/benchmarks.md, "A faster dual step").
  beta_lr: 0.1
  # The setting that meets the reliability targets at 300k but the cost (docs/benchmarks.md, "Reliability"):
  # c_{-1} = 0, T's labels from a slow copy of Q, T fitted along 8 steps of its own mean chain beside eq. (5), and T's
  # lean updates (2 steps a rollout on 1024 demonstration steps, 300 after the CVAE). 10 seeds at 300k per
  # demonstration set: all at 1.00 and holding, sub-task accuracy 0.90 and 0.88; at 1M, 10 shipped-set seeds at 1.00
  # and holding, accuracy 0.89.
  initial_latent: "zero"
  label_tau: 0.05
  transition_horizon: 8
  transition_steps: 2
  transition_batch_size: 1024
  pretrain_epochs: 50
  pretrain_transition_steps: 300
  pretrain_kl_coef: 0.1
  policy_kwargs: "dict(net_arch=[64, 64])"
  # Added for the zoo commands; none of these changes what is trained.
  normalize: false
  env_wrapper: null
  demonstrations: null
  callback:
    - sb3_hgail.callbacks.LatentImageCallback:
        every_n_rollouts: 10
    - sb3_hgail.callbacks.HParamCallback

# The paper's set-up for Fetch: a four-dimensional latent, CVAE pre-training, 1.2M steps. States are standardised
# with the demonstrations' statistics (normalize_states), fixed for the run, rather than by VecNormalize, whose
# statistics drift away from those the pre-trained policy was fitted on.
FetchPickAndPlaceFlat-v1:
  n_timesteps: !!float 1.2e6
  policy: 'MlpPolicy'
  n_envs: 8
  normalize: false
  env_wrapper: null
  n_steps: 256
  batch_size: 256
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
  demonstrations: null
  normalize_states: true
  latent_dim: 4
  mi_coef: 0.1
  # Per dimension, as for the toy cars: the bound on KL(T || r) over the 4 dimensions is 8 nats.
  kl_limit: 2.0
  transition_steps: 5
  pretrain_epochs: 50
  pretrain_kl_coef: 0.1
  posterior_weighting: "none"
  # Gentler PPO steps than the toy cars': they fine-tune a pre-trained policy that already succeeds (the cvae_t2m
  # rows of docs/benchmarks.md); in exploratory runs the toy cars' settings lost more of that success early on.
  learning_rate: !!float 1e-4
  clip_range: 0.1
  policy_kwargs: "dict(net_arch=[256, 256])"
  callback:
    - sb3_hgail.callbacks.LatentImageCallback:
        every_n_rollouts: 20
    - sb3_hgail.callbacks.HParamCallback

# Primitive tasks (the paper's Table 2): rl-zoo's tuned PPO settings for the v4 tasks with HierGAIL's arguments
# beside them, a one-dimensional latent and no pre-training (the paper pre-trains for Fetch only). The budget is
# 1M steps, the zoo experts' own, where the paper trained 2M. The HalfCheetah and Hopper policies keep SB3's tanh
# activations where rl-zoo's use ReLU. docs/benchmarks.md has what they measured.
HalfCheetah-v5:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_envs: 1
  normalize: "dict(norm_obs=True, norm_reward=False)"
  env_wrapper: null
  batch_size: 64
  n_steps: 512
  gamma: 0.98
  learning_rate: !!float 2.0633e-05
  ent_coef: 0.000401762
  clip_range: 0.1
  n_epochs: 20
  gae_lambda: 0.92
  max_grad_norm: 0.8
  vf_coef: 0.58096
  demonstrations: null
  latent_dim: 1
  mi_coef: 0.1
  kl_limit: 2.0
  transition_steps: 5
  pretrain_epochs: 0
  policy_kwargs: "dict(log_std_init=-2, ortho_init=False, net_arch=dict(pi=[256, 256], vf=[256, 256]))"
  callback:
    - sb3_hgail.callbacks.LatentImageCallback:
        every_n_rollouts: 50
    - sb3_hgail.callbacks.HParamCallback

Walker2d-v5:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_envs: 1
  normalize: "dict(norm_obs=True, norm_reward=False)"
  env_wrapper: null
  batch_size: 32
  n_steps: 512
  gamma: 0.99
  learning_rate: !!float 5.05041e-05
  ent_coef: 0.000585045
  clip_range: 0.1
  n_epochs: 20
  gae_lambda: 0.95
  max_grad_norm: 1
  vf_coef: 0.871923
  demonstrations: null
  latent_dim: 1
  # -log(1 - D), eq. (4): the task ends in a fall, and a negative r_D would pay for falling at once.
  disc_reward: "gail"
  mi_coef: 0.1
  kl_limit: 2.0
  transition_steps: 5
  pretrain_epochs: 0
  # SB3's default policy, which rl-zoo's Walker2d entry keeps (its HalfCheetah and Hopper entries set 256-256).
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]))"
  callback:
    - sb3_hgail.callbacks.LatentImageCallback:
        every_n_rollouts: 50
    - sb3_hgail.callbacks.HParamCallback

Hopper-v5:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_envs: 1
  normalize: "dict(norm_obs=True, norm_reward=False)"
  env_wrapper: null
  batch_size: 32
  n_steps: 512
  gamma: 0.999
  learning_rate: !!float 9.80828e-05
  ent_coef: 0.00229519
  clip_range: 0.2
  n_epochs: 5
  gae_lambda: 0.99
  max_grad_norm: 0.7
  vf_coef: 0.835671
  demonstrations: null
  latent_dim: 1
  # -log(1 - D), eq. (4): the task ends in a fall, and a negative r_D would pay for falling at once.
  disc_reward: "gail"
  # lambda_1: at 0.1 the MI reward took a fifth to two fifths of r_D's size, and 3 seeds returned 37% of the
  # expert's; at 0.01, 88% (docs/benchmarks.md). A task without sub-tasks gives the latent nothing to find.
  mi_coef: 0.01
  kl_limit: 2.0
  transition_steps: 5
  pretrain_epochs: 0
  policy_kwargs: "dict(log_std_init=-2, ortho_init=False, net_arch=dict(pi=[256, 256], vf=[256, 256]))"
  callback:
    - sb3_hgail.callbacks.LatentImageCallback:
        every_n_rollouts: 50
    - sb3_hgail.callbacks.HParamCallback
