# wetgran: wgserverd (+ wgsim, wgclient) and the web page in a slim Debian 12 image.
#   docker build -f docker/Dockerfile -t wetgran .        (context: the repository root)
#   podman build --format docker --network=host -f docker/Dockerfile -t wetgran .
# See docs/container.md.

# ---- build stage: compilers and -dev packages -------------------------------------------------------
FROM docker.io/library/debian:bookworm AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      g++ make cmake pkg-config \
      libboost1.81-dev nlohmann-json3-dev libeigen3-dev libsqlite3-dev zlib1g-dev libcli11-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt ./
COPY common common
COPY server server
COPY client client
COPY web web
ARG JOBS=2
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DWETGRAN_WERROR=OFF \
      -DCMAKE_INSTALL_PREFIX=/usr/local \
 && cmake --build build -j"${JOBS}" --target wgserverd wgsim wgclient \
 && mkdir -p /out/bin /out/share/wetgran \
 && cp build/server/wgserverd build/common/wgsim build/client/wgclient /out/bin/ \
 && strip /out/bin/* \
 && cp -r web /out/share/wetgran/web \
 && rm -rf /out/share/wetgran/web/node_modules

# ---- runtime stage: the binaries, the web page and their shared libraries only ----------------------
FROM docker.io/library/debian:bookworm AS runtime
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends libsqlite3-0 zlib1g \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/* \
 && useradd --system --uid 10001 --user-group --home-dir /var/lib/wetgran --shell /usr/sbin/nologin wetgran \
 && mkdir -p /var/lib/wetgran && chown wetgran:wetgran /var/lib/wetgran
COPY --from=build /out/bin/ /usr/local/bin/
COPY --from=build /out/share/wetgran/ /usr/local/share/wetgran/
USER wetgran
WORKDIR /var/lib/wetgran
VOLUME ["/var/lib/wetgran"]
# WETGRAN_PORT: the port the health check asks; keep it equal to the --listen port.
ENV WETGRAN_PORT=8080
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
  CMD wgclient --server "http://127.0.0.1:${WETGRAN_PORT}" health > /dev/null || exit 1
# Inside the container the daemon listens on all of the container's interfaces; publish the port on
# the host's loopback only (compose.yaml: "127.0.0.1:8080:8080").
ENTRYPOINT ["wgserverd", "--db", "/var/lib/wetgran/wetgran.db", "--web-root", "/usr/local/share/wetgran/web"]
CMD ["--listen", "0.0.0.0:8080", "--workers", "2"]
