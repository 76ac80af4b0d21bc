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
