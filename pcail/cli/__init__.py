"""The ``pcail`` command line (:mod:`pcail.cli.main`)."""
