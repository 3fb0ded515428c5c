"""The run service: FastAPI REST API, database models, auth and the queue client."""
