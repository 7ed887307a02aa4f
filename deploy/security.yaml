# uwb-autocal with DDS Security: the simulated demo of deploy/demo.yaml (see its comments for every
# key of the anchors:, calibrator:, localizer:, devices: and sim: sections), with every participant
# authenticated (PKI-DH), access-controlled (a signed governance and per-identity signed
# permissions) and every rt/uwb/* topic encrypted (AES-GCM). Fast DDS 2.9 on Debian 12 is built with
# the builtin security plugins; nothing else is needed.
#
#   scripts/make_security.sh /tmp/uwb-demo/security    # a test CA, identities, governance, permissions
#   build/bin/uwb_launch deploy/security.yaml
#
# ---- The security: section ---------------------------------------------------------------------
# security:
#   keys: DIR                 # folder written by scripts/make_security.sh (relative to this file):
#                             #   DIR/ca.cert.pem, DIR/governance.p7s, DIR/<identity>/cert.pem,
#                             #   key.pem, permissions.p7s
#   identities:               # optional: participant name -> identity; these are the defaults:
#     uwb_bridge: bridge          # publishes /uwb/ranges, reads /uwb/calibration/command
#     uwb_calibrator: calibrator  # reads ranges and commands; publishes maps, markers, status, its
#                                 #   periodic START and the anchors' /tf frames
#     uwb_localizer: localizer    # reads maps and ranges; publishes /uwb/tags, the per-tag poses and
#                                 #   the tags' /tf frames
#     uwb_ctl: operator           # publishes commands; may read every topic (uwb_ctl echo ...)
#     uwb_launch: monitor         # the demo monitor: reads maps, fixes, status and commands
#   # an identity may also be given as files:
#   #   my_node: {certificate: a.pem, private_key: a.key.pem, permissions: a.permissions.p7s}
#   identity_ca: FILE         # optional; default DIR/ca.cert.pem (the CA of the identity certificates)
#   permissions_ca: FILE      # optional; default identity_ca (the CA that signed governance and permissions)
#   governance: FILE          # optional; default DIR/governance.p7s
#   enabled: true             # optional; false runs without security but keeps the section
#
# The CAs and the governance must exist when the file is loaded; an identity's certificate, key and
# permissions only on the machine that runs that participant. A participant without security (or
# with a certificate of another CA, or permissions not signed by the permissions CA) does not
# discover the others, and an identity cannot create a writer or reader its permissions do not
# grant (e.g. the localizer cannot publish /uwb/calibration/command). Every participant of the
# domain must then run with security: a stock ROS 2 node needs SROS2 keys from the same CA.
# Odometry topics (anchors[].odometry_topic) lie outside rt/uwb/*: the calibrator may read rt/*odom*
# (make_security.sh --odometry "rt/robot1/odom ..." grants other names). rt/tf too: the calibrator
# and the localizer may publish it, the operator read it; it is encrypted like every topic.

security:
  keys: /tmp/uwb-demo/security

domain_id: 0
network: demo-secure

anchors:                     # calibration order: 1 is the origin, 2 defines +x, 3 and 4 lie at +y
  - id: 1
    height: 0.3              # antennas on the robots, all at 0.3 m
  - id: 2
    height: 0.3
  - id: 3
    height: 0.3
  - id: 4
    height: 0.3

calibrator:
  dimensions: 2
  measurements_per_pair: 5   # the firmware's MAX_ITER: a round takes about 1 s
  estimate_bias: false
  period_s: 5                # every 10 steps of 0.5 s

localizer:
  dimensions: 2              # the anchors are coplanar: z is not observable
  tag_height: 1.0

devices:
  - {port: $run_dir/anchor1, protocol: tiers-autocal, role: anchor, id: 1, range_offset: -0.3574}
  - {port: $run_dir/anchor2, protocol: tiers-autocal, role: anchor, id: 2, range_offset: -0.3574}
  - {port: $run_dir/anchor3, protocol: tiers-autocal, role: anchor, id: 3, range_offset: -0.3574}
  - {port: $run_dir/anchor4, protocol: tiers-autocal, role: anchor, id: 4, range_offset: -0.3574}
  - {port: $run_dir/tag1, protocol: pans-shell, role: tag, id: 0x1A01}
  - {port: $run_dir/tag2, protocol: pans-shell, role: tag, id: 0x1A02}
  - {port: $run_dir/tag3, protocol: pans-tlv, role: tag, id: 0x1A03}

sim:
  seed: 7
  step_s: 0.5
  steps: 60
  ground_truth: $run_dir/ground_truth.csv
  area: {min: [-5.0, -5.0, 0.0], max: [20.0, 12.0, 2.0]}
  anchors:                   # a formation drifting along +x, each robot with its own heading
    - {id: 1, position: [0.0, 0.0, 0.3], motion: {model: paper, velocity: [0.08, 0.02, 0.0], noise: 0.03, max_step: 0.1}}
    - {id: 2, position: [8.0, 0.0, 0.3], motion: {model: paper, velocity: [0.10, -0.02, 0.0], noise: 0.03, max_step: 0.1}}
    - {id: 3, position: [8.0, 6.0, 0.3], motion: {model: paper, velocity: [0.06, 0.04, 0.0], noise: 0.03, max_step: 0.1}}
    - {id: 4, position: [0.0, 6.0, 0.3], motion: {model: paper, velocity: [0.08, 0.00, 0.0], noise: 0.03, max_step: 0.1}}
  tags:                      # inside the anchors' hull, following it
    - {id: 0x1A01, position: [2.5, 2.0, 1.0], motion: {model: in_hull, noise: 0.01}}
    - {id: 0x1A02, position: [5.5, 4.0, 1.0], motion: {model: in_hull, noise: 0.01}}
    - {id: 0x1A03, position: [4.0, 3.0, 1.0], motion: {model: in_hull, noise: 0.01}}
  ranging:
    anchors:                 # the TIERS firmware's raw ranges, as real DWM1001s give them: every
      model: dwm1001         # device +0.19 +- 0.055 m (the devices' range_offset -0.3574 leaves
      dropout_probability: 0.01  # +0.02 m a pair and the spread), pair errors of 0.07 m, NLOS pairs
    tags:                    # PANS: +0.088 +- 0.06 m per device (the localizer tracks each tag's
      model: dwm1001         # offset), pair errors of 0.053 m
      dropout_probability: 0.02
  pans:
    max_anchors: 4
    anchor_positions: initial
  faults:                    # mild wire faults the bridge must skip and count
    - {at_s: 8, port: $run_dir/tag1, kind: garbage, count: 48}
    - {at_s: 14, port: $run_dir/tag2, kind: truncate, count: 2}
    # - {at_s: 20, port: $run_dir/tag3, kind: vanish, duration_s: 3}

# ---- The launch: section (read by uwb_launch only; see also launch/README.md) ------------------
# Without it (as here) `uwb_launch deploy/demo.yaml` runs: uwb_sim (first; its exit ends the
# launch), one `uwb_bridge --device PORT` per anchor device, one uwb_bridge with every tag device,
# uwb_calibrator and uwb_localizer (once the sim's ports exist), each with --config this file and
# ROS_DOMAIN_ID = domain_id (the environment's ROS_DOMAIN_ID wins). To choose yourself:
# launch:
#   grace_s: 5               # SIGTERM -> SIGKILL on stop
#   port_timeout_s: 15       # how long wait_for_ports waits for every devices[].port
#   processes:               # started in this order
#     - name: sim            # unique name (log file logs/<name>.log); default: the file name
#       executable: uwb_sim  # next to uwb_launch, then PATH; or a path
#       args: []             # after --config FILE (pass_config: false leaves that out)
#       restart: never       # never | on-failure (default) | always; backoff 0.5 s .. 8 s
#       ends_launch: true    # the launch ends when it exits
#     - {name: bridge1, executable: uwb_bridge, args: [--device, $run_dir/anchor1], wait_for_ports: true}
#     - {name: calibrator, executable: uwb_calibrator, wait_for_ports: true, max_restarts: 10}
# -------------------------------------------------------------------------------------------------
