# Static step test of the plate angle theta_x (paper 5.1) with the predictive mode: as
# step-theta-x.yaml, the commands aimed at what the tool will read once they have executed (the
# corrections in flight subtracted, the lag measured from the robot's path frames).
# The cell needs nothing special: the square wave is the daemon's commissioning test signal
# (test_signal in daemon_set below).
surface:
  type: grid                 # flat, 300 x 300 mm
  dx_mm: 300
  dy_mm: 300
  z_mm: [[0, 0], [0, 0]]
  start_mm: [157, 157]       # off the grid's vertices
operator:
  type: joystick
  script: [[0, 0, 0, false]] # never enabled: no tangential motion
mode: shared
preset: paper
speed_mm_s: 0
duration_s: 25               # two and a half periods of the square wave
seed: 1
daemon_set:
  control.prediction.enabled: true
  test_signal.axis: theta_x
  test_signal.amplitude: 6.0
  test_signal.frequency_hz: 0.1
