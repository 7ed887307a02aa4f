# Added to deploy/compose.yaml for networks without multicast (many Wi-Fi set-ups, VPNs, cloud
# networks): a Fast DDS Discovery Server (`fastdds discovery`) in a container of its own, and every
# participant its client through ROS_DISCOVERY_SERVER, which names the server by its service name
# (compose's DNS on the network), so no fixed address is needed.
#
#   docker compose -p uwb-autocal -f deploy/compose.yaml -f deploy/compose.discovery-server.yaml up -d
#   docker compose -p uwb-autocal -f deploy/compose.yaml -f deploy/compose.discovery-server.yaml run --rm ctl calibrate
#   podman-compose -p uwb-autocal -f deploy/compose.yaml -f deploy/compose.discovery-server.yaml \
#     up -d discovery devices calibrator localizer
x-client: &client
  environment:
    ROS_DISCOVERY_SERVER: discovery:11811
  depends_on:
    - discovery

services:
  discovery:
    image: uwb-autocal:0.1
    init: true
    restart: unless-stopped
    command: ["discovery"]
    environment:
      UWB_DISCOVERY_ID: "0"
      UWB_DISCOVERY_PORT: "11811"
    networks:
      - uwb

  devices: *client
  calibrator: *client
  localizer: *client
  ctl: *client
