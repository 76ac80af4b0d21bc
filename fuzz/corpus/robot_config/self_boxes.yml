laser:
  source: log
  log: a.log
  self_boxes: [[-0.6, 0.45, -0.4, 0.6], [-0.15, -0.15, 0, 0]]
  match_predict_motion: true
  match_min_translation_m: 0
  match_min_rotation_deg: 0
