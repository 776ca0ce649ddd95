# wgserverd with its store on a named volume, reachable only from this host (127.0.0.1:8080).
#   docker compose -f docker/compose.yaml up -d --build      (or: podman-compose -f docker/compose.yaml up -d)
services:
  wgserverd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: localhost/wetgran:latest
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - wetgran-data:/var/lib/wetgran
    command: ["--listen", "0.0.0.0:8080", "--workers", "${WETGRAN_WORKERS:-2}"]
    restart: unless-stopped
    stop_grace_period: 30s
volumes:
  wetgran-data:
