# The run service image: API and workers (python -m pcail_service api | worker | setup)
# with the dashboard at /. Built by docker-compose.yml from the repository root.
# Three stages: the dashboard (Node, from the lock file), the wheel (which
# carries the packages, the migrations and the dashboard's build), the service.
# tests/test_packaging.py runs the first two stages' steps outside Docker.

FROM node:20-slim AS dashboard
WORKDIR /src/frontend
COPY frontend/package.json frontend/package-lock.json ./
RUN npm ci --no-audit --no-fund
COPY frontend/ ./
RUN npm run build

FROM python:3.11-slim AS wheel
ENV PIP_NO_CACHE_DIR=1
WORKDIR /src
COPY pyproject.toml setup.py README.md ./
COPY pcail pcail
COPY pcail_service pcail_service
COPY pcail_workers pcail_workers
COPY --from=dashboard /src/frontend/dist frontend/dist
RUN pip wheel --no-deps -w /wheels .

FROM python:3.11-slim
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    MUJOCO_GL=egl \
    OMP_NUM_THREADS=1 \
    PIP_NO_CACHE_DIR=1

RUN apt-get update \
    && apt-get install -y --no-install-recommends libegl1 libgl1 libglib2.0-0 \
    && rm -rf /var/lib/apt/lists/*

COPY --from=wheel /wheels /wheels
RUN pip install "$(ls /wheels/pcail-*.whl)[service]" && rm -rf /wheels

RUN useradd --create-home pcail && mkdir -p /var/lib/pcail && chown pcail /var/lib/pcail
USER pcail
WORKDIR /home/pcail
ENV PCAIL_DATA_DIR=/var/lib/pcail
EXPOSE 8000
CMD ["python", "-m", "pcail_service", "api"]
