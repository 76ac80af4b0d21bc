camera:
  source: simulated
  people_crops: ../shared/datasets/inria-person/pos_val.lst
  width: 572
  height: 434
  fov_deg: 60
