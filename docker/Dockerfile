# One image for both services (sim_server, estimator_service). No registry is reachable, so
# both stages start from local base images made by docker/make_base_image.sh (debootstrapped
# and imported): the build stage from the tool-chain base (already holds every -dev package,
# so this build needs no network), the shipped stage from the run-time-only base.
#
#   sudo docker/make_base_image.sh
#   docker build -f docker/Dockerfile -t legwheel:latest .        # from the repository root
#   docker-compose -f docker/compose.yaml up --abort-on-container-exit   # or: docker compose
ARG BUILD_BASE=legwheel/bookworm-build:latest
ARG RUN_BASE=legwheel/bookworm-run:latest

FROM ${BUILD_BASE} AS build
WORKDIR /src
# Only the sources the two services need (no build trees, tests or benchmarks, whatever the
# builder does with .dockerignore files).
COPY CMakeLists.txt ./
COPY common common/
COPY model model/
COPY tools tools/
COPY idl idl/
COPY transport transport/
COPY estimator_service estimator_service/
COPY evaluation evaluation/
COPY gaits gaits/
COPY sim_server sim_server/
COPY foxglove_bridge foxglove_bridge/
COPY web/msg web/msg/
COPY config config/
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLEGWHEEL_BUILD_TESTS=OFF \
      -DLEGWHEEL_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)" --target sim_server estimator_service estimator_replay \
      foxglove_bridge \
 && install -D -s -t /opt/legwheel/bin build/sim_server/sim_server \
      build/estimator_service/estimator_service build/estimator_service/estimator_replay \
      build/foxglove_bridge/foxglove_bridge \
 && mkdir -p /opt/legwheel/gaits \
 && cp -r config /opt/legwheel/config && cp -r gaits/data/. /opt/legwheel/gaits/

FROM ${RUN_BASE}
COPY --from=build /opt/legwheel /opt/legwheel
COPY docker/cyclonedds.xml /etc/legwheel/cyclonedds.xml
ENV PATH=/opt/legwheel/bin:$PATH \
    LEGWHEEL_CONFIG_DIR=/opt/legwheel/config \
    LEGWHEEL_GAIT_DIR=/opt/legwheel/gaits \
    CYCLONEDDS_URI=file:///etc/legwheel/cyclonedds.xml
WORKDIR /runs
# compose.yaml gives each container its command; alone, the image lists the options.
CMD ["estimator_service", "--help"]
