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
  scan_matching: true             # correct each scan's odometry pose against the map before the grid (false: the poses as given)
  track_motion: true              # report only objects whose track moved consistently (false: every moving cluster)
  blob_min_cells: 1               # far walkers on a few returns standing out of the scan: smallest such cluster reported [cells] (0: off)
  recede_max_m: 0.3               # with blobs: a far blob's return is moving when its beam crossed free a cell hit this close in front of it [m] (0: off)
  merge_distance_m: 0.4           # objects whose extents are this close are one target (a person's two legs, docs/POINTING.md "Session 19") [m] (0: off)
  merge_max_extent_m: 0.5         # ... when the merged object is at most this long [m]
  coast_report_s: 0.3             # a moving track no object took is still reported this long after its last measurement while the scan has returns on its prediction in cells seen free moments ago [s] (0: off)
  coast_min_returns: 3            # ... at least this many returns [beams]
  match_min_translation_m: 0.005  # scan matching: match once odometry moved this far (0 with match_min_rotation_deg 0: every scan, a log without odometry) [m]
  match_min_rotation_deg: 0.25    # scan matching: ... or turned this much [deg]
  match_predict_motion: false     # scan matching: seed each search with the last matches' motion odometry did not explain (true for a laser without odometry, with match_min_translation_m 0 and match_min_rotation_deg 0)
  self_boxes: []                  # the robot's own body in the laser frame, [[x0, y0, x1, y1], ...] (x ahead, y left): returns inside are dropped (lookout track --estimate-self-mask finds them) [m]
  leg_model: ""                   # leg classifier (.lkleg, e.g. models/legs_v1.lkleg): each object's person_score (empty: off)
  legs: true                      # with leg_model: also report leg-like segments near moving people (the stance leg) as objects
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
  bundle: ""                      # instead of the model: a bundle (lookout export): its model, and its settings replace the bundled keys
  peer: ""                        # instead of the model: opencv-default | dt-svm | none (no detector)
  scale_step: 1.1                 # pyramid scale step
  stride: 8                       # window stride [px] (a multiple of the cell size)
  first_scale: 1.3                # factor of the first pyramid level (> 1 upsamples; with min_height_px 0)
  min_height_px: 0                # smallest person height [px] (0: first_scale gives the first level)
  max_height_px: 0                # largest person height [px] (0: any)
  max_levels: 64                  # pyramid levels at most
  pad_px: 0                       # replicated border on every side [px]: windows may cross the image's edge (0: none)
  approximate_levels: 3           # approximated pyramid: levels resampled after each exact one (0: exact)
  interpolation: area             # pyramid levels: linear | area (INTER_AREA when shrinking)
  max_candidates: 5000            # only the best this many windows go to NMS (0: all)
  box: person                     # reported box: window | person (INRIA H96 person in the window)
  box_height_fraction: 0.75       # box person: the person's share of the window height
  box_aspect: 0.41                # box person: width / height of the person box
  nms: greedy                     # greedy | opencv | none
  nms_iou: 0.5                    # greedy NMS: suppress above this IoU
  nms_min_overlap: 0              # greedy NMS: also suppress above this intersection over the smaller box (0: off)
  nms_group_threshold: 1          # opencv NMS: minimum neighbours of a group
  nms_group_eps: 0.2              # opencv NMS: relative difference of similar boxes
ptu:
  device: emulator                # emulator, or a serial device, e.g. /dev/ttyUSB0
  timeout_ms: 200                 # per reply [ms]
  reconnect_interval_ms: 1000     # between reconnection tries [ms]
  resolution_arcsec: 185.1428     # angle of one step [arcsec] (PR)
  speed_steps: 1800               # pan speed [steps/s] (PS)
  acceleration_steps: 4000        # pan acceleration [steps/s^2] (PA)
  base_speed_steps: 1000          # pan base speed [steps/s] (PB, the D46's default; 0: leave the unit's)
  query_limits: true              # read the pan limits from the unit (PN/PX) on connect (false: the two keys below)
  pan_min_steps: -3090            # pan limit [steps] (query_limits false)
  pan_max_steps: 3090             # pan limit [steps] (query_limits false)
  pan_direction: 1                # +1: positive steps turn counter-clockwise; -1: clockwise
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
  target_choice: nearest          # nearest | person: the nearest person-like track (laser.leg_model), else the nearest
  target_min_person_score: 0      # person: a track's person score must reach this (0: legs_v1's decision threshold)
  target_person_memory_s: 1       # person: a track's score is its best over this recent past [s]
  anticipation_s: 0.6             # predictive: frame the track predicted nearest this far ahead [s]; 0: off
  walker_memory_s: 8              # remember walkers lost at the laser's view edge this long [s]; 0: off
  leave_for_next: true            # predictive: leave the target for a firm coming one when both do not fit
output:
  jsonl: ""                       # per-cycle JSON lines (FILE)
  summary: ""                     # the summary, one JSON document (FILE)
  render: ""                      # folder of side-by-side PNG renders (DIR)
  render_every: 25                # render every Nth camera frame [frames]
