# The paper's dynamic test at 75 mm/s (dynamic-75-programmed.yaml) with the predictive mode
# (daemon_set: control.prediction.enabled): the same object, timing and operator; the
# corrections aim at the surface fitted ahead, where each command will execute.
surface:
  type: sine                 # the paper's test object: 500 x 70 mm, 20 mm peak-to-peak,
  length_mm: 500             # one wave along it (src/cell/README.md: why not two)
  width_mm: 70
  amplitude_mm: 10
  wavelength_mm: 500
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
