# lookout run --config FILE: the robot's configuration (detail: tools/run/robot_config.h,
# docs/POINTING.md). Every key is optional; an unknown key is an error naming it and its
# line. Angles in degrees. This file is `lookout run --print-config`: the defaults, which
# live in the components' options structs (a test keeps the two equal).
laser:
  source: simulator               # simulator | log | hokuyo
  scenario: static                # static | moving | crowded | loop (simulator)
  seed: 1                         # simulator seed
  duration_s: 0                   # laser time to run [s]; 0: the scenario's own (hokuyo: no limit)
  log: ""                         # source log: FLASER, ROBOTLASER1, CMU, gzip, ROS1 bag
  topic: ""                       # a ROS bag's sensor_msgs/LaserScan topic (empty: its only one)
  device: ""                      # source hokuyo: a UTM-30LX (SCIP 2.0), e.g. /dev/ttyACM0 or `lookout laser-emulator`
  mount: [0, 0, 0]                # [x, y, theta] of the laser in the robot frame [m, m, deg] (hokuyo, bags, FLASER)
  timeout_ms: 200                 # hokuyo: longest wait for one scan [ms]
  max_silence_s: 5                # hokuyo: the run ends after this long without a scan [s]
  rate_hz: 40                     # scan rate [Hz] (simulator; a log's replay)
  resolution_m: 0.03              # runtime grid cell [m] (the paper's 1 cm is lookout track's default)
  neighbour_radius: 1             # static-neighbour filter [cells]
  track_gate_m: 0.25              # hysteresis gate of the moving objects [m]
camera:
  source: simulated               # simulated | video | index | none
  video: ""                       # source video: a file, e.g. /usr/share/doc/opencv-doc/examples/data/vtest.avi
  index: 0                        # source index: the camera's number
  people_crops: ""                # simulated: person crop list, e.g. ../shared/datasets/inria-person/pos_val.lst
  width: 572                      # image width [px]
  height: 434                     # image height [px]
  fov_deg: 60                     # horizontal field of view [deg]
detector:
  model: ""                       # cascade model (.lkm); empty: the shipped models/inria_scene15_weighted_h992.lkm
  peer: ""                        # instead of the model: opencv-default | dt-svm | none (no detector)
  scale_step: 1.1                 # pyramid scale step
ptu:
  device: emulator                # emulator, or a serial device, e.g. /dev/ttyUSB0
  timeout_ms: 200                 # per reply [ms]
  reconnect_interval_ms: 1000     # between reconnection tries [ms]
  resolution_arcsec: 185.1428     # angle of one step [arcsec] (PR)
  speed_steps: 1800               # pan speed [steps/s] (PS)
  acceleration_steps: 4000        # pan acceleration [steps/s^2] (PA)
  base_speed_steps: 1000          # pan base speed [steps/s] (PB, the D46's default; 0: leave the unit's)
pointing:
  rule: paper                     # paper | predictive
  column_model: linear            # linear | pinhole
  th_u_px: 40                     # fusion threshold Th_u [px]
  roi_detection: true             # search only the laser-guided strip (false: whole frames)
  mount: [0, 0, 0]                # [x, y, theta] of the PTU in the robot frame [m, m, deg]
  deadband_fraction: 0.3          # predictive: re-aim beyond this fraction of FOV/2
  target_max_coast_s: 0.05        # a track unmeasured longer is no target [s]
  target_min_speed_mps: 0.3       # slower tracks are no target [m/s]
  target_min_span_s: 0.75         # a new track must have moved this long to become the target [s]
  target_switch_margin_m: 0       # keep the target unless another is nearer by more [m]
  target_heir_gate_m: 0.5         # a new track this close to where a lost candidate was is that walker [m]; 0: off
  anticipation_s: 0.6             # predictive: frame the track predicted nearest this far ahead [s]; 0: off
  walker_memory_s: 8              # remember walkers lost at the laser's view edge this long [s]; 0: off
  leave_for_next: true            # predictive: leave the target for a firm coming one when both do not fit
output:
  jsonl: ""                       # per-cycle JSON lines (FILE)
  summary: ""                     # the summary, one JSON document (FILE)
  render: ""                      # folder of side-by-side PNG renders (DIR)
  render_every: 25                # render every Nth camera frame [frames]
