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
