# The deployment of deploy/compose.yaml, mounted into every container as /etc/uwb/deployment.yaml.
# Each participant reads the parts it needs (see deploy/demo.yaml for every key). The "devices"
# container runs the launch: section below: uwb_sim's DWM1001 emulators on pseudo-terminals and
# the uwb_bridge that owns them. For real devices, drop sim: and the sim process, point devices[]
# at the serial ports and pass them to that container (deploy/README.md).
#
# The participant profile comes from UWB_PARTICIPANT_PROFILE=udp_only (compose.yaml): containers
# on one network do not share /dev/shm. A participant_profile: key here would win over it.
domain_id: 0                 # ROS_DOMAIN_ID (compose.yaml passes it) overrides this
network: compose

anchors:                     # calibration order: 1 is the origin, 2 defines +x, 3 and 4 lie at +y
  - {id: 1, height: 0.3}
  - {id: 2, height: 0.3}
  - {id: 3, height: 0.3}
  - {id: 4, height: 0.3}

calibrator:
  dimensions: 2
  measurements_per_pair: 5
  estimate_bias: false
  period_s: 10               # recalibrate every 10 s; uwb_ctl calibrate asks for one at once
  state_file: /var/lib/uwb/anchors.yaml   # the calibrator container's volume

localizer:
  dimensions: 2
  tag_height: 1.0

devices:
  - {port: /tmp/uwb/anchor1, protocol: tiers-autocal, role: anchor, id: 1, range_offset: -0.3574}
  - {port: /tmp/uwb/anchor2, protocol: tiers-autocal, role: anchor, id: 2, range_offset: -0.3574}
  - {port: /tmp/uwb/anchor3, protocol: tiers-autocal, role: anchor, id: 3, range_offset: -0.3574}
  - {port: /tmp/uwb/anchor4, protocol: tiers-autocal, role: anchor, id: 4, range_offset: -0.3574}
  - {port: /tmp/uwb/tag1, protocol: pans-shell, role: tag, id: 0x1A01}
  - {port: /tmp/uwb/tag2, protocol: pans-tlv, role: tag, id: 0x1A02}

sim:
  seed: 7
  step_s: 0.5
  steps: 0                   # until the container stops
  area: {min: [-5.0, -5.0, 0.0], max: [20.0, 12.0, 2.0]}
  anchors:                   # robots drifting along +x (the paper's motion model)
    - {id: 1, position: [0.0, 0.0, 0.3], motion: {model: paper, velocity: [0.02, 0.01, 0.0], noise: 0.03, max_step: 0.1}}
    - {id: 2, position: [8.0, 0.0, 0.3], motion: {model: paper, velocity: [0.03, -0.01, 0.0], noise: 0.03, max_step: 0.1}}
    - {id: 3, position: [8.0, 6.0, 0.3], motion: {model: paper, velocity: [0.01, 0.02, 0.0], noise: 0.03, max_step: 0.1}}
    - {id: 4, position: [0.0, 6.0, 0.3], motion: {model: paper, velocity: [0.02, 0.00, 0.0], noise: 0.03, max_step: 0.1}}
  tags:
    - {id: 0x1A01, position: [2.5, 2.0, 1.0], motion: {model: in_hull, noise: 0.01}}
    - {id: 0x1A02, position: [5.5, 4.0, 1.0], motion: {model: in_hull, noise: 0.01}}
  ranging:
    anchors: {sigma: 0.035, sigma_per_m: 0.001, offset: 0.3574, quantum: 0.01, nlos_probability: 0.02, nlos_min: 0.3, nlos_max: 2.0}
    tags: {sigma: 0.04, sigma_per_m: 0.001, quantum: 0.001, nlos_probability: 0.02, nlos_min: 0.3, nlos_max: 2.0}
  pans: {max_anchors: 4, anchor_positions: initial}

launch:                      # the "devices" container: `uwb-entrypoint devices` = uwb_launch --quiet
  grace_s: 5
  processes:
    - {name: sim, executable: uwb_sim, restart: never, ends_launch: true}
    - {name: bridge, executable: uwb_bridge, wait_for_ports: true}
