"""3D replays of episodes with viser: scenes, scene recordings, the viewer.

- :mod:`~pcail.replay.episode`: rollout recordings and dataset trajectories
  as one :class:`Episode` (states per frame, per-step values, USV layout).
- :mod:`~pcail.replay.poses`: node poses per frame (``frame_poses``): MuJoCo
  bodies by ``mj_forward``, the Pendulum arm, the USV boat.
- :mod:`~pcail.replay.draw_mujoco`, :mod:`~.draw_pendulum`,
  :mod:`~.draw_usv`: the scenes (MuJoCo geoms through mjviser, the lake).
- :mod:`~pcail.replay.build`: ``build_replay(recording) -> bytes``, a viser
  scene recording that viser's client plays with ``?playbackPath=``.
- :mod:`~pcail.replay.timeline`: the per-frame values shown beside it.
- :mod:`~pcail.replay.scene_file`: reading a ``.viser`` file back (node poses
  at a time), for checks.
- :mod:`~pcail.replay.assets`: the viewer page and viser's client build.

This package is the only part of ``pcail`` that imports viser; ``import
pcail.replay`` itself imports nothing heavy. See ``docs/replay.md``.
"""
