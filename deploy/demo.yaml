# uwb-autocal demo: the set-up of the TIERS 2020 paper ("Autocalibration of a Mobile UWB
# Localization System for Ad-Hoc Multi-Robot Deployments in GNSS-Denied Environments"), simulated.
# Four anchors ride on robots that drift (a constant direction plus noise, at most 0.1 m per step
# and axis); three tags stay inside their hull. The anchors run the TIERS autocalibration firmware
# (anchor 1, the first, is the initiator); the tags run Decawave PANS, two spoken to over the shell
# and one over the TLV API. uwb_sim (`uwb_sim --config deploy/demo.yaml`) creates the device ports
# under $run_dir/ as symlinks to pseudo-terminals; uwb_bridge reads the same file. $run_dir in
# any string of this file is the run folder: under uwb_launch a folder of that launch
# (/tmp/uwb_launch_<pid>, printed when it starts, with the logs in it), else UWB_RUN_DIR from the
# environment, else /tmp/uwb-<network>-domain<domain id>. So two demos (two domains, or one right
# after another) never fight over a device path. Write plain paths to choose them yourself.
# 60 steps of 0.5 s: the demo runs for 30 s; the calibrator recalibrates every 10 steps (5 s).
#
# ---- The sim: section (read by uwb_sim only; see also sim/README.md) -------------------------
# sim:
#   seed: 7                 # std::mt19937_64 seed; the same seed gives the same run
#   step_s: 0.5             # world step period, seconds (the emulator steps in real time)
#   steps: 60               # stop after this many steps (0 = until SIGINT/SIGTERM) ...
#   duration_s: 0           # ... or after this many seconds (give one of the two)
#   ground_truth: FILE      # CSV time,step,kind,id,x,y,z per entity per step (time = Unix time);
#                           #   relative paths are relative to this file
#   area: {min: [x, y, z], max: [x, y, z]}   # everything stays inside (reflected at the faces);
#                           #   default: the initial positions' box grown by 5 m (x, y), 0.5 m (z)
#   anchors:                # true positions and motion, by id (every id of anchors:, unless
#     - id: 1               #   anchors[].position gives the true position)
#       position: [x, y, z]
#       motion: static | {model: paper, velocity: [vx, vy, vz] m/s, noise: m (uniform +-, x,y,
#                per step), max_step: 0.1 (per axis, per step)}
#             | {model: random_walk, noise: m (Gaussian sigma per step, x,y), max_step: m}
#   tags:                   # every tag device needs one; more are fine (ground truth only)
#     - id: 0x1A01          # the tag's 16-bit short address
#       position: [x, y, z]
#       motion: static | paper | random_walk (as above)
#             | {model: in_hull, weights: [w per anchor] (default: from position, or equal),
#                noise: sigma of the weights' random walk per step}   # a convex combination of
#                                                                      # the anchors; z stays
#   ranging:                # what a measurement of true distance d looks like
#     anchors:              # anchor <-> anchor (the TIERS rounds); defaults shown
#       model: simple       #   simple: the keys below from these defaults | dwm1001: real DWM1001
#                           #   ranges, fitted to the TIERS/LIAS data (docs/real_ranges.md,
#                           #   sim/include/uwb/sim/dwm1001.hpp), the keys below then override it
#       sigma: 0.04         #   noise stddev sigma + sigma_per_m * d, metres (dwm1001: 0.025)
#       sigma_per_m: 0.0
#       offset: 0.0         #   site-wide constant offset (antenna delay); bias = offset + bias_per_m * d
#       bias_per_m: 0.0
#       quantum: 0.01       #   values truncated to this (the firmware's (int)(m*100)); 0 = none
#       nlos_probability: 0 #   chance a link is NLOS for a measurement: + uniform [nlos_min, nlos_max]
#       nlos_min: 0.3       #   (dwm1001: 0; its NLOS belongs to the pair's geometry, below)
#       nlos_max: 3.0
#       dropout_probability: 0   # chance a measurement (a whole pair in a round) is missing
#       max_range: 0        #   nothing beyond this true distance (0 = no limit)
#       device_offset_mean: 0    # each device adds mean + sd * z to every range it takes part in,
#       device_offset_sd: 0      #   z ~ N(0,1) once per device and run (one z per device for both
#                                #   links; dwm1001 anchors: 0.19 / 0.055 raw, tags: 0.088 / 0.06)
#       pair_sigma: 0            # a pair's systematic error, the same for all its samples, fixed
#                                #   while the pair stands (dwm1001: anchors 0.07, tags 0.053) ...
#       pair_correlation_m: 0.5  #   ... an AR(1) in the pair's relative-position change:
#                                #   rho = exp(-|change| / this) between two measurements
#       pair_nlos_fraction: 0    # share of pairs whose geometry adds a NLOS excess uniform in
#       pair_nlos_min: 0.15      #   [pair_nlos_min, pair_nlos_max] (dwm1001: anchors 0.08,
#       pair_nlos_max: 0.7       #   tags 0.04), re-drawn with probability 1 - rho
#       pair_far_nlos_fraction: 0  # ... and a rarer share with a large one (dwm1001: 0.01, 0.005)
#       pair_far_nlos_min: 0.5
#       pair_far_nlos_max: 3.0
#     tags: {...}           # tag <-> anchor (PANS); same keys; defaults sigma 0.05, quantum 0.001
#                           #   (dwm1001: sigma 0.02, quantum 0.001, the LIAS fit)
#   tiers:                  # timing of a round: N(N-1) pairs x (pair_timeout_s + M x interval)
#     measurements_per_pair: M   # default calibrator.measurements_per_pair
#     pair_timeout_s: 0.065
#     measurement_interval_s: 0.0035
#   pans:
#     max_anchors: 4        # PANS ranges with at most this many (the nearest); 0 = all
#     anchor_positions: initial  # what the tags' PANS believes: initial (true at step 0) | true | configured
#     stream_period_s: 0.1  # lec/les/lep rate (10 Hz; the shell's `aurs` changes it)
#   faults:                 # schedule; the same faults can be sent at run time (--control FIFO)
#     - {at_s: 10, port: $run_dir/tag1, kind: garbage, count: 64}     # random bytes
#     - {at_step: 30, port: ..., kind: truncate, count: 2}    # next 2 lines/frames cut short
#     - {at_s: 12, port: ..., kind: vanish, duration_s: 3}    # unplugged; back after 3 s (0 = never)
#     - {at_s: 15, port: ..., kind: stuck_tlv, duration_s: 5} # PANS ignores shell entry
#     - {at_s: 20, port: ..., kind: hang, duration_s: 2}      # silent, then reboots
# -------------------------------------------------------------------------------------------------

domain_id: 0
network: demo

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
  estimate_bias: false       # default true: solve the devices' range offsets (their common value and
                             # each device's share) with the positions; 4 anchors in 2-D cannot
                             # determine them, so the demo's emulated devices are corrected in devices:
  period_s: 5                # every 10 steps of 0.5 s
  # refuse_ambiguous_outliers: false   # true: refuse a round whose NLOS ranges cannot be located
  #                                    # (default: publish the best map, the suspects' covariance grown)

# How real ranges err (shared by the calibrator and the localizer). The defaults are fitted to real
# DWM1001/DW1000 data with motion-capture truth (docs/real_ranges.md, scripts/fit_range_model.py).
# range_model:
#   systematic_sigma_m: 0.07   # per-pair error that averaging does not remove (multipath, antenna
#                              # orientation): sigma^2 = sample_sd^2 / samples + this^2
#   offset_sigma_m: 0.06       # spread of the devices' range offsets about their common value

localizer:
  dimensions: 2              # the anchors are coplanar: z is not observable
  tag_height: 1.0
  # use_propagated_map: true  # (default) also fix against /uwb/anchors/propagated

# tf2 and RViz: the calibrator puts the anchors on /tf (<network>/anchor_<id> below <network>, the
# current map's frames max_rate_hz times a second) and every map on /uwb/anchors/markers (RViz:
# MarkerArray, durability transient local); the localizer puts each tag's fix on /tf
# (<network>/tag_<hex4>, at most max_rate_hz per tag). Defaults shown; `tf: false` turns both off.
# tf:
#   anchors: true
#   tags: true
#   max_rate_hz: 10

# ---- Odometry between calibrations (not used by this demo: uwb_sim publishes no odometry) -------
# Give each anchor its robot's nav_msgs/msg/Odometry topic and the calibrator propagates the map
# between calibrations (/uwb/anchors/propagated) and requests a round when the propagated
# uncertainty passes trigger_sigma_m (period_s may then be 0). Planar, gauge frame: dimensions 2,
# no fixed anchors. Defaults shown.
# anchors:
#   - {id: 1, odometry_topic: /robot1/odom}
# calibrator:
#   odometry:
#     trigger_sigma_m: 0.15          # largest 1-sigma axis of any propagated anchor, metres
#     scale_sigma: 0.02              # relative error of odometry distances
#     heading_drift_sigma_rad: 0.01  # drift of the robots' shared heading per interval
#     floor_sigma_m: 0.002           # per-sample floor for drivers publishing zero covariance
#     publish_period_s: 0.1          # propagated map at most this often
#     min_interval_s: 1.0            # no triggered round sooner than this after the last
# -------------------------------------------------------------------------------------------------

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
