"""Driving a task from the browser: human demonstrations recorded into a dataset.

The one place where the API process steps a simulation itself. This is an
allowed exception to "the backend never trains in-process": a drive session
is interactive, one boat, a few hundred numpy steps a minute, with no
learning in it, and queueing it to a worker would only add latency between
the operator's key press and the boat's answer.

Modules: :mod:`~pcail_service.drive.mixing` (throttle and steering to the twin
thrusters), :mod:`~pcail_service.drive.episode` (one episode: steps, the state sent
to the browser, the recorded arrays),
:mod:`~pcail_service.drive.recording_datasets` (a finished episode appended to
its dataset as a new file version),
:mod:`~pcail_service.drive.connection` (the fixed-rate loop of one websocket).
"""
