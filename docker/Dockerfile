# One image for both services (sim_server, estimator_service), built from the local base image
# made by docker/make_base_image.sh (no registry is reachable: the base is debootstrapped and
# imported locally, and already holds every package the build needs, so this build is offline).
#
#   sudo docker/make_base_image.sh
#   docker build -f docker/Dockerfile -t legwheel:latest .        # from the repository root
#   docker compose -f docker/compose.yaml up
ARG BASE=legwheel/bookworm-base:latest

FROM ${BASE} AS build
WORKDIR /src
COPY . /src
RUN rm -rf build && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLEGWHEEL_BUILD_TESTS=OFF \
      -DLEGWHEEL_BUILD_BENCH=OFF -DCMAKE_INSTALL_PREFIX=/opt/legwheel \
 && cmake --build build -j"$(nproc)" --target sim_server estimator_service \
 && mkdir -p /opt/legwheel/bin /opt/legwheel/config \
 && cp build/sim_server/sim_server build/estimator_service/estimator_service /opt/legwheel/bin/ \
 && cp -r config/. /opt/legwheel/config/ \
 && mkdir -p /opt/legwheel/gaits && cp -r gaits/data/. /opt/legwheel/gaits/

FROM ${BASE}
COPY --from=build /opt/legwheel /opt/legwheel
COPY docker/cyclonedds.xml /etc/legwheel/cyclonedds.xml
ENV PATH=/opt/legwheel/bin:$PATH \
    LEGWHEEL_CONFIG_DIR=/opt/legwheel/config \
    LEGWHEEL_GAIT_DIR=/opt/legwheel/gaits \
    CYCLONEDDS_URI=file:///etc/legwheel/cyclonedds.xml
# No default command: compose.yaml runs one service per container.
CMD ["estimator_service", "--help"]
