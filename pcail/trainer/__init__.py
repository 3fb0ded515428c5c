"""The training loop: SB3 PPO against a learned reward, evaluation, checkpoints."""
