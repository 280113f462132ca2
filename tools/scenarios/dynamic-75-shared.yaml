# Shared control on the paper's object: the operator pushes the stick along the object, the
# computer compensates (paper 3.1). Paper timing.
surface:
  type: sine                 # the paper's test object: 500 x 70 mm, 20 mm peak-to-peak,
  length_mm: 500             # one wave along it (src/cell/README.md: why not two)
  width_mm: 70
  amplitude_mm: 10
  wavelength_mm: 500
operator:
  type: joystick
  script: [[0, 0, 0, false], [1.0, 1.0, 0, true]]  # still for 1 s, then full deflection along +x
mode: shared
preset: paper
speed_mm_s: 75               # the speed at full deflection (contourd motion.v_max_mm_s)
duration_s: 30
seed: 1
