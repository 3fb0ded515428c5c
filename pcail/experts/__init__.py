"""Expert policies for the MuJoCo tasks, trained by the project (PPO; ARS for Swimmer).

The committed experts live under ``weights/<env_id>/`` as small policy-only
``.npz`` exports (actor weights plus observation-normalisation statistics);
``weights/experts.json`` records how each was trained and its measured
returns. :class:`pcail.experts.policy.ExpertPolicy` runs them with numpy only;
:mod:`pcail.experts.train` (needs torch and SB3) and :mod:`pcail.experts.ars`
(Swimmer's linear policy) reproduce them (``benchmarks/train_experts.sh``).
"""
