# The distributed run service: PostgreSQL, Redis (broker), MinIO (S3 artifacts),
# a one-shot setup (migrations, first admin, bundled datasets), the API, and a
# worker service to scale:  docker-compose up -d --scale worker=4
# Every PCAIL_* setting is documented in docs/deploy.md. There are no default
# secrets: copy .env.example to .env and replace every change-me (the services
# refuse to start with them unless PCAIL_DEV_MODE=1, docs/deploy.md). Put a TLS
# reverse proxy in front of the api (docs/deploy.md, TLS and reverse proxy).
version: "3.8"

x-service-env: &service-env
  PCAIL_DATABASE_URL: postgresql+psycopg://pcail:${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD (.env.example)}@postgres:5432/pcail
  PCAIL_BROKER_URL: redis://redis:6379/0
  PCAIL_S3_BUCKET: ${PCAIL_S3_BUCKET:-pcail}
  PCAIL_S3_ENDPOINT_URL: http://minio:9000
  AWS_ACCESS_KEY_ID: ${MINIO_ROOT_USER:-pcail}
  AWS_SECRET_ACCESS_KEY: ${MINIO_ROOT_PASSWORD:?set MINIO_ROOT_PASSWORD (.env.example)}
  PCAIL_HEARTBEAT_TIMEOUT_S: ${PCAIL_HEARTBEAT_TIMEOUT_S:-60}
  PCAIL_DEV_MODE: ${PCAIL_DEV_MODE:-0}

x-service: &service
  build:
    context: .
    dockerfile: pcail_service/Dockerfile
  image: pcail-service:latest
  restart: unless-stopped

services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: pcail
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD (.env.example)}
      POSTGRES_DB: pcail
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U pcail -d pcail"]
      interval: 5s
      timeout: 3s
      retries: 20

  redis:
    image: redis:7
    command: ["redis-server", "--appendonly", "yes"]
    volumes:
      - redis-data:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 20

  minio:
    image: minio/minio:latest
    command: ["server", "/data", "--console-address", ":9001"]
    environment:
      MINIO_ROOT_USER: ${MINIO_ROOT_USER:-pcail}
      MINIO_ROOT_PASSWORD: ${MINIO_ROOT_PASSWORD:?set MINIO_ROOT_PASSWORD (.env.example)}
    volumes:
      - minio-data:/data
    healthcheck:
      test: ["CMD", "mc", "ready", "local"]
      interval: 5s
      timeout: 3s
      retries: 20

  minio-bucket:
    image: minio/mc:latest
    depends_on:
      minio:
        condition: service_healthy
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >-
        mc alias set store http://minio:9000 "$$MINIO_ROOT_USER" "$$MINIO_ROOT_PASSWORD"
        && mc mb --ignore-existing "store/$$PCAIL_S3_BUCKET"
    environment:
      MINIO_ROOT_USER: ${MINIO_ROOT_USER:-pcail}
      MINIO_ROOT_PASSWORD: ${MINIO_ROOT_PASSWORD:?set MINIO_ROOT_PASSWORD (.env.example)}
      PCAIL_S3_BUCKET: ${PCAIL_S3_BUCKET:-pcail}

  setup:
    <<: *service
    restart: "no"
    command: ["python", "-m", "pcail_service", "setup"]
    environment:
      <<: *service-env
      PCAIL_ADMIN_EMAIL: ${PCAIL_ADMIN_EMAIL:-admin@localhost}
      PCAIL_ADMIN_PASSWORD: ${PCAIL_ADMIN_PASSWORD:-}
    depends_on:
      postgres:
        condition: service_healthy
      minio-bucket:
        condition: service_completed_successfully

  api:
    <<: *service
    command: ["python", "-m", "pcail_service", "api"]
    environment:
      <<: *service-env
      PCAIL_HOST: 0.0.0.0
      PCAIL_PORT: "8000"
      # API processes sharing the port (0: one per core of the container)
      PCAIL_API_WORKERS: ${PCAIL_API_WORKERS:-0}
      # the reverse proxy's address: only its X-Forwarded-For / -Proto are
      # believed (never "*" while the port is reachable without the proxy)
      FORWARDED_ALLOW_IPS: ${FORWARDED_ALLOW_IPS:-127.0.0.1}
    ports:
      - "${PCAIL_PORT:-8000}:8000"
    depends_on:
      setup:
        condition: service_completed_successfully
      redis:
        condition: service_healthy
    healthcheck:
      test:
        - CMD
        - python
        - -c
        - "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/v1/health', timeout=3)"
      interval: 10s
      timeout: 5s
      retries: 10

  worker:
    <<: *service
    command: ["python", "-m", "pcail_service", "worker"]
    environment:
      <<: *service-env
    # a worker that dies (kill -9, OOM) is started again; its run is marked
    # lost by the API's reaper and resumes from its checkpoint on retry
    restart: unless-stopped
    stop_grace_period: 60s
    depends_on:
      setup:
        condition: service_completed_successfully
      redis:
        condition: service_healthy
    healthcheck:
      test:
        - CMD
        - python
        - -m
        - celery
        - -A
        - pcail_workers.celery_app
        - inspect
        - ping
        - --timeout=5
      interval: 30s
      timeout: 15s
      retries: 5

volumes:
  postgres-data:
  redis-data:
  minio-data:
