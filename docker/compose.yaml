# sim_server and estimator_service as two containers on one bridge network, talking DDS with
# unicast discovery (cyclonedds.xml). Works with docker-compose 1.29 (Debian bookworm) and the
# compose plugin. Build the image first (see Dockerfile), then, from the repository root:
#   docker-compose -p legwheel -f docker/compose.yaml up --abort-on-container-exit --exit-code-from sim-server
# The run stops when sim-server is done; its exit code is the result. Recordings (sensors.csv,
# truth.csv, commands.csv, estimates.csv) and summary.json land in $LEGWHEEL_RUNS/<scenario>
# (default docker/runs/<scenario>). LEGWHEEL_SCENARIO (trot), LEGWHEEL_DURATION (20 simulated s)
# and ROS_DOMAIN_ID (0) come from the environment.
# Optional live view in Foxglove: add --profile foxglove (foxglove_bridge on ws://127.0.0.1:8765).
services:
  estimator:
    image: legwheel:latest
    hostname: estimator
    command: >
      estimator_service --domain ${ROS_DOMAIN_ID:-0} --namespace corgi --robot-id 0
      --stats-period 5
    # SCHED_FIFO 20 (estimator_service's default --rt-priority), as on a robot: the estimator
    # does not wait behind other work for a CPU. Needs CAP_SYS_NICE; where the kernel also
    # limits realtime time per cgroup (CONFIG_RT_GROUP_SCHED) the engine must grant some
    # (docker run --cpu-rt-runtime), otherwise the service logs one warning and runs with
    # normal scheduling. IPC_LOCK: the service locks its memory in RAM (--lock-memory, on by
    # default; without it, one warning and it runs unlocked).
    cap_add: [SYS_NICE, IPC_LOCK]
    networks: [dds]
    stop_signal: SIGTERM    # clean shutdown: the service prints its counters

  sim-server:               # no '_' in DDS peer host names (see cyclonedds.xml)
    image: legwheel:latest
    hostname: sim-server
    depends_on: [estimator]
    # lockstep: waits (--connect-timeout, 30 s) for the estimator, then every sample waits for
    # its estimate, so a lost link fails the run instead of passing silently.
    command: >
      sim_server --scenario ${LEGWHEEL_SCENARIO:-trot} --duration ${LEGWHEEL_DURATION:-20} --mode lockstep
      --domain ${ROS_DOMAIN_ID:-0} --namespace corgi --robot-id 0
      --record /runs/${LEGWHEEL_SCENARIO:-trot} --progress 1
    volumes:
      - ${LEGWHEEL_RUNS:-./runs}:/runs
    networks: [dds]

  foxglove-bridge:          # optional: docker-compose --profile foxglove -f docker/compose.yaml up
    image: legwheel:latest
    hostname: foxglove-bridge
    profiles: [foxglove]
    depends_on: [estimator]
    # Subscribes to rt/corgi/... and rt/clock; Foxglove connects to ws://127.0.0.1:8765.
    command: >
      foxglove_bridge --address 0.0.0.0 --port 8765 --domain ${ROS_DOMAIN_ID:-0} --namespace corgi
    ports:
      - "127.0.0.1:8765:8765"
    networks: [dds]
    stop_signal: SIGINT

networks:
  dds:
    driver: bridge
