# The run service image: API and workers (python -m backend api | worker | setup).
# Built by docker-compose.yml from the repository root.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    MUJOCO_GL=egl \
    OMP_NUM_THREADS=1 \
    PIP_NO_CACHE_DIR=1

RUN apt-get update \
    && apt-get install -y --no-install-recommends libegl1 libgl1 libglib2.0-0 \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /app
COPY pyproject.toml README.md alembic.ini ./
COPY pcail pcail
COPY backend backend
COPY workers workers
COPY alembic alembic
RUN pip install -e .

RUN useradd --create-home pcail && mkdir -p /var/lib/pcail && chown pcail /var/lib/pcail
USER pcail
ENV PCAIL_DATA_DIR=/var/lib/pcail
EXPOSE 8000
CMD ["python", "-m", "backend", "api"]
