laser:
  source: simulator
  scenario: moving
  seed: 1
  duration_s: 0
  mount: [0, 0, 0]
  timeout_ms: 200
  max_silence_s: 5
  rate_hz: 40
  resolution_m: 0.03
  neighbour_radius: 1
  track_gate_m: 0.25
camera:
  source: simulated
  people_crops: ../shared/datasets/inria-person/pos_val.lst
  width: 572
  height: 434
  fov_deg: 60
detector:
  model: models/inria_scene15_weighted_h992.lkm
  scale_step: 1.1
ptu:
  device: emulator
  timeout_ms: 200
  reconnect_interval_ms: 1000
  resolution_arcsec: 185.1428
  speed_steps: 1800
  acceleration_steps: 4000
  base_speed_steps: 1000
pointing:
  rule: predictive
  column_model: linear
  th_u_px: 40
  roi_detection: true
  mount: [0, 0, 0]
  deadband_fraction: 0.3
  target_max_coast_s: 0.05
  target_min_speed_mps: 0.3
  target_min_span_s: 0.75
  target_switch_margin_m: 0
  target_heir_gate_m: 0.5
  anticipation_s: 0.6
  walker_memory_s: 8
  leave_for_next: true
output:
  summary: run-summary.json
  render_every: 25
