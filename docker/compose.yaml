# docker compose -f docker/compose.yaml up --build
# PostgreSQL and two waypath replicas sharing it, each with the API keys below.
# The keys' SHA-256 hashes are configured, never the keys: these two are the hashes of
# "change-me-planner" and "change-me-admin" (`printf %s KEY | sha256sum`); replace both.
x-waypath: &waypath
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: waypath:0.1.0
  environment:
    WAYPATH_DATABASE_URL: postgresql+psycopg://waypath:waypath@postgres:5432/waypath
    WAYPATH_API_KEYS: >-
      [{"name": "planner", "sha256": "430fcde12c0767bd9176cb4bbee3e7b5fa5c68a7d86e03d4489a931d32f31184", "scopes": ["plan", "store"]},
       {"name": "admin", "sha256": "ba30f59c2ec033f40fcd0f8dc89c9765a4d4ed51ee5140e915a8b3ccd2b43986", "scopes": ["plan", "store", "admin"]}]
    WAYPATH_PLANNER_WORKERS: "0"
    WAYPATH_SOLVE_TIMEOUT: "20"
  depends_on:
    postgres:
      condition: service_healthy
  healthcheck:
    test: ["CMD", "python", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=4).status == 200 else 1)"]
    interval: 10s
    timeout: 5s
    start_period: 60s
    retries: 3
  restart: unless-stopped

services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: waypath
      POSTGRES_PASSWORD: waypath
      POSTGRES_DB: waypath
    volumes:
      - waypath-postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U waypath -d waypath"]
      interval: 5s
      timeout: 5s
      retries: 10
    restart: unless-stopped

  waypath-1:
    <<: *waypath
    ports:
      - "8001:8000"

  waypath-2:
    <<: *waypath
    ports:
      - "8002:8000"

volumes:
  waypath-postgres:
