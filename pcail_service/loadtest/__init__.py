"""The run service under a lab's load (``pcail bench service``).

:mod:`pcail_service.loadtest.lab` fills a database with a realistic lab,
:mod:`pcail_service.loadtest.locustfile` is what each simulated dashboard user
requests, :mod:`pcail_service.loadtest.background` the writers (reporting runs) and
viewers (open event streams) beside them, :mod:`pcail_service.loadtest.bench` starts
the service, runs locust headless per scenario and writes the report.
"""
