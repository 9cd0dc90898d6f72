# sim_server and estimator_service as two containers on one bridge network, talking DDS with
# unicast discovery (cyclonedds.xml). Build the image first (see Dockerfile), then:
#   docker compose -f docker/compose.yaml up
# Recordings and summary.json land in ./runs on the host.
name: legwheel
services:
  estimator:
    image: legwheel:latest
    hostname: estimator
    command: >
      estimator_service --robot /opt/legwheel/config/robot.yaml
      --config /opt/legwheel/config/estimator.yaml
      --domain ${ROS_DOMAIN_ID:-0} --namespace corgi --robot-id 0
    environment:
      CYCLONEDDS_URI: file:///etc/legwheel/cyclonedds.xml
    networks: [dds]
    stop_signal: SIGTERM
    restart: unless-stopped

  sim_server:
    image: legwheel:latest
    hostname: sim_server
    depends_on: [estimator]
    # --mode/--domain/--namespace/--robot-id are the DDS options of sim_server (issue 6).
    command: >
      sim_server --scenario trot --duration 20 --mode lockstep
      --domain ${ROS_DOMAIN_ID:-0} --namespace corgi --robot-id 0
      --record /runs/trot
    environment:
      CYCLONEDDS_URI: file:///etc/legwheel/cyclonedds.xml
    volumes:
      - ./runs:/runs
    networks: [dds]

networks:
  dds:
    driver: bridge
