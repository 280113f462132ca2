# Static step test of the extension dz (paper 5.1): the TCP stands still on a flat surface
# while contourd's set point follows a 0.1 Hz square wave at 50 % amplitude
# (4 mm, 50 % of the 8 mm stroke).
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
  test_signal.axis: dz
  test_signal.amplitude: 4.0
  test_signal.frequency_hz: 0.1
