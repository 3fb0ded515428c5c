"""The run service under a lab's load (``pcail bench service``).

:mod:`backend.loadtest.lab` fills a database with a realistic lab,
:mod:`backend.loadtest.locustfile` is what each simulated dashboard user
requests, :mod:`backend.loadtest.background` the writers (reporting runs) and
viewers (open event streams) beside them, :mod:`backend.loadtest.bench` starts
the service, runs locust headless per scenario and writes the report.
"""
