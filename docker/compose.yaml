# docker compose -f docker/compose.yaml up --build
services:
  waypath:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: waypath:0.1.0
    ports:
      - "8000:8000"
    environment:
      WAYPATH_DATABASE_URL: sqlite:////data/waypath.sqlite3
      WAYPATH_PLANNER_WORKERS: "0"
    volumes:
      - waypath-data:/data
    restart: unless-stopped

volumes:
  waypath-data:
