# The paper's object at 250 mm/s (the hard speed cap) with the egm preset (dynamic-100-egm.yaml:
# an EgmRobot every 4 ms, about 58 ms from a reference to motion) and the predictive mode: the
# robot's measured poses are its path frames, the references sent its commanded path.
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
preset: egm
speed_mm_s: 250
duration_s: 30
seed: 1
daemon_set:
  control.prediction.enabled: true
