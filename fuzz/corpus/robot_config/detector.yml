detector:
  model: models/inria_scene15_weighted_h992.lkm
  scale_step: 1.1
