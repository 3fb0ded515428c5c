"""PCAIL: Progressive Confidence-based Adversarial Imitation Learning.

``import pcail`` stays light: the heavy modules (torch, gymnasium, SB3, mujoco)
are imported by the submodules that need them. The training entry point is
:func:`pcail.train.run`.
"""

__version__ = "0.2.0"
