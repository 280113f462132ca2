# The two-wave object (stress-wave250-75-programmed.yaml: the normal turns 0.36 deg per mm at the
# crests) with the predictive mode (daemon_set: control.prediction.enabled): the blind
# horizon it learns from its own errors has to slow it well below the set speed.
surface:
  type: sine                 # 500 x 70 mm, 20 mm peak-to-peak (the paper's object),
  length_mm: 500             # two waves along it
  width_mm: 70
  amplitude_mm: 10
  wavelength_mm: 250
operator:
  type: programmed
  direction_deg: 0           # along the object (tool +x)
mode: programmed
preset: paper
speed_mm_s: 75
duration_s: 30
seed: 1
daemon_set:
  control.prediction.enabled: true
