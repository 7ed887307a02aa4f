# uwb-autocal on containers: one service per participant, all from the image of deploy/Dockerfile,
# all reading deploy/compose.deployment.yaml (mounted as /etc/uwb/deployment.yaml). Works with
# `docker compose` and with `podman-compose` (also Debian 12's 1.0.3; make test-containers runs it).
#
#   docker compose -p uwb-autocal -f deploy/compose.yaml up --build -d            # multicast discovery
#   docker compose -p uwb-autocal -f deploy/compose.yaml run --rm ctl calibrate   # the operator's client
#   docker compose -p uwb-autocal -f deploy/compose.yaml run --rm ctl echo tags
#
#   podman-compose -p uwb-autocal -f deploy/compose.yaml up -d devices calibrator localizer
#   podman-compose -p uwb-autocal -f deploy/compose.yaml run --rm -T --no-deps ctl calibrate
#
# Through a Discovery Server instead of multicast: add deploy/compose.discovery-server.yaml
# (-f deploy/compose.yaml -f deploy/compose.discovery-server.yaml), see that file.
#
# Only what the tools do alike is used here. podman-compose 1.0.3 passes `${VAR:-}` (an empty
# default) on literally, ignores `name:` and `profiles:` (name the services to `up`) and a
# network's `ipam:` (it picks the address range itself), and rejects a service's fixed
# `ipv4_address` (KeyError); docker-compose 1.29 (Debian 12's) rejects `name:`. So there is no
# `name:` (-p names the project, else it is the folder's name, `deploy`), and nothing depends on an
# address: the participants find each other by multicast on the `uwb` network, the Discovery
# Server by its service name.
#
# Every participant uses the `udp_only` participant profile (UWB_PARTICIPANT_PROFILE): containers
# that share a network but not /dev/shm discover each other and then exchange no data through
# Fast DDS's shared-memory transport (deploy/README.md, "The /dev/shm trap").
x-participant: &participant
  image: uwb-autocal:0.1
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  init: true
  restart: unless-stopped
  environment:
    UWB_PARTICIPANT_PROFILE: udp_only
    ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
  volumes:
    - ./compose.deployment.yaml:/etc/uwb/deployment.yaml:ro
  networks:
    - uwb

services:
  # uwb_sim (DWM1001 emulators on pseudo-terminals) and uwb_bridge, supervised by uwb_launch.
  # With real devices: remove the sim, and pass the serial ports, e.g.
  #   devices: ["/dev/ttyACM0:/dev/ttyACM0"]
  devices:
    <<: *participant
    command: ["devices"]

  # Its last map survives restarts in the volume calibrator-state: map ids continue from it.
  calibrator:
    <<: *participant
    command: ["calibrator"]
    volumes:
      - ./compose.deployment.yaml:/etc/uwb/deployment.yaml:ro
      - calibrator-state:/var/lib/uwb

  localizer:
    <<: *participant
    command: ["localizer"]

  # The operator's client: `docker compose run --rm ctl calibrate | echo anchors|tags|ranges|status`
  # (podman-compose: `run --rm -T --no-deps ctl ...`; its `up` without service names starts this
  # one too, which prints one status and exits).
  ctl:
    <<: *participant
    profiles: ["tools"]
    restart: "no"
    entrypoint: ["/usr/local/bin/uwb-entrypoint", "ctl"]
    command: ["echo", "status", "--count", "1"]

volumes:
  calibrator-state:

networks:
  uwb:
