# lookout run --config configs/robot.example.yml
# Every key is optional (defaults shown); an unknown key is an error naming it and its line.
# Layout and meaning: detect/pointing/robot_config.h, docs/POINTING.md.
laser:
  source: simulator        # simulator | log | hokuyo
  scenario: moving         # static | moving | crowded | loop (simulator)
  seed: 1
  duration_s: 0            # 0: the scenario's own length
  # log: path/to/scans.robotlaser1.log.gz   (source: log; FLASER, ROBOTLASER1, CMU, gzip, ROS1 bag)
  # topic: /scan           # a ROS bag's sensor_msgs/LaserScan topic (default: its only one)
  # device: /dev/ttyACM0   (source: hokuyo; a UTM-30LX over SCIP 2.0, or `lookout laser-emulator`)
  mount: [0, 0, 0]         # x, y (m), theta (deg) of the laser in the robot frame (hokuyo, bags, FLASER)
  timeout_ms: 200          # hokuyo: longest wait for one scan
  max_silence_s: 5         # hokuyo: the run ends after this long without a scan
  rate_hz: 40
  resolution_m: 0.03       # runtime grid (the paper's 1 cm is lookout track's default)
  neighbour_radius: 1      # static-neighbour filter, cells
  track_gate_m: 0.25
camera:
  source: simulated        # simulated | video | index | none
  # video: /usr/share/doc/opencv-doc/examples/data/vtest.avi
  # index: 0
  people_crops: ../shared/datasets/inria-person/pos_val.lst
  width: 572
  height: 434
  fov_deg: 60
detector:
  model: models/inria_scene15_weighted_h992.lkm   # or peer: opencv-default | dt-svm | none
  scale_step: 1.1
ptu:
  device: emulator         # or a serial device, e.g. /dev/ttyUSB0
  timeout_ms: 200
  reconnect_interval_ms: 1000
  resolution_arcsec: 185.1428
  speed_steps: 1800
  acceleration_steps: 4000
  base_speed_steps: 1000
pointing:
  rule: predictive         # paper | predictive
  column_model: linear     # linear | pinhole
  th_u_px: 40
  roi_detection: true
  mount: [0, 0, 0]         # x, y (m), theta (deg) of the PTU in the robot frame
  deadband_fraction: 0.3
  target_max_coast_s: 0.05
  target_min_speed_mps: 0.3
  target_min_span_s: 0.75   # a new track must have moved for this long to become the target
  target_switch_margin_m: 0
  target_heir_gate_m: 0.5   # a new track this close to where a lost candidate was is that walker; 0: off
  anticipation_s: 0.6       # predictive: frame the track predicted nearest this far ahead; 0: off
  walker_memory_s: 8        # remember walkers lost at the laser's view edge this long; 0: off
  leave_for_next: true      # predictive: leave the target for a firm coming one when both do not fit
output:
  summary: run-summary.json
  # json: run.jsonl
  # render: run-renders
  render_every: 25
