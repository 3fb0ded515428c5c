"""Celery app and thin tasks that run training through pcail.training.run."""
