# uwb-autocal on containers: one service per participant, all from the image of deploy/Dockerfile,
# all reading deploy/compose.deployment.yaml (mounted as /etc/uwb/deployment.yaml).
#
#   docker compose -f deploy/compose.yaml up --build                 # multicast discovery
#   ROS_DISCOVERY_SERVER=172.28.0.2:11811 \
#     docker compose -f deploy/compose.yaml --profile discovery-server up --build
#                                                                     # through a Discovery Server
#   docker compose -f deploy/compose.yaml run --rm ctl calibrate     # the operator's client
#   docker compose -f deploy/compose.yaml run --rm ctl echo tags
#
# Every participant uses the `udp_only` participant profile (UWB_PARTICIPANT_PROFILE): containers
# that share a network but not /dev/shm discover each other and then exchange no data through
# Fast DDS's shared-memory transport (deploy/README.md, "The /dev/shm trap").
name: uwb-autocal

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
    # Empty: SIMPLE discovery over multicast. <ip>:<port>: every participant is a client of
    # that Discovery Server (the discovery service below, profile discovery-server).
    ROS_DISCOVERY_SERVER: ${ROS_DISCOVERY_SERVER:-}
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

  calibrator:
    <<: *participant
    command: ["calibrator"]
    volumes:
      - ./compose.deployment.yaml:/etc/uwb/deployment.yaml:ro
      - calibrator-state:/var/lib/uwb

  localizer:
    <<: *participant
    command: ["localizer"]

  # Optional Fast DDS Discovery Server (`fastdds discovery`), at a fixed address so that
  # ROS_DISCOVERY_SERVER can name it.
  discovery:
    <<: *participant
    profiles: ["discovery-server"]
    command: ["discovery"]
    environment:
      UWB_DISCOVERY_ID: "0"
      UWB_DISCOVERY_LISTEN: 172.28.0.2
      UWB_DISCOVERY_PORT: "11811"
    networks:
      uwb:
        ipv4_address: 172.28.0.2

  # The operator's client: `docker compose run --rm ctl calibrate | echo anchors|tags|ranges|status`.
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
    ipam:
      config:
        - subnet: 172.28.0.0/24
