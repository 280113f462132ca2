# tools/run-scenario's own test: the tool resting on a flat surface for 3 s in lockstep, contourd
# compensating, no tangential motion.
surface:
  type: grid
  dx_mm: 300
  dy_mm: 300
  z_mm: [[0, 0], [0, 0]]
  start_mm: [157, 157]
operator:
  type: joystick
  script: [[0, 0, 0, false]]
mode: shared
preset: paper
speed_mm_s: 0
duration_s: 3
seed: 1
daemon_set:
  control.prediction.enabled: true
