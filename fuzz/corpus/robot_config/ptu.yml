ptu:
  device: emulator
  timeout_ms: 200
  reconnect_interval_ms: 1000
  resolution_arcsec: 185.1428
  speed_steps: 1800
  acceleration_steps: 4000
  base_speed_steps: 1000
