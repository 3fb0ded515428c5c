"""``pcail bench``: the paper's experiments as resumable suites of runs.

Modules, one job each:

- :mod:`~pcail.bench.suites`: the declarative suites (``smoke``, ``cpu``,
  ``paper``): which (method, task, dataset, label fraction, seed) runs, on
  which budget;
- :mod:`~pcail.bench.datasets`: where each suite dataset comes from (peer
  files, the bundled set, generated and cached sets);
- :mod:`~pcail.bench.store`: the suite folder, the run folders and the suite
  index; what is done, what resumes, what is missing;
- :mod:`~pcail.bench.runner`: the runs in parallel worker processes with a
  progress bar; :mod:`~pcail.bench.remote`: the same runs submitted to the
  run service;
- :mod:`~pcail.bench.records`: stored runs read back as plain records;
  :mod:`~pcail.bench.stats` and :mod:`~pcail.bench.tables`: pure functions
  from records to numbers, tables and verdicts; :mod:`~pcail.bench.paper`:
  the paper's own numbers known here;
- :mod:`~pcail.bench.figures` and :mod:`~pcail.bench.report`: ``report.md``
  and its PNG figures;
- :mod:`~pcail.bench.speed` and :mod:`~pcail.bench.imitation_peer`: training
  speed of every method, and our GAIL against the ``imitation`` library's;
- :mod:`~pcail.bench.cli`: the ``pcail bench`` command.
"""
