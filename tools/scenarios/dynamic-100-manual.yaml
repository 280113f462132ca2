# The dynamic test of dynamic-100-programmed.yaml with compensation off (mode manual): the
# operator pushes the stick fully along the object and nothing follows the surface. The plate
# must lose contact or leave its range: proof that the controller keeps it on the surface.
surface:
  type: sine                 # the paper's test object: 500 x 70 mm, 20 mm peak-to-peak,
  length_mm: 500             # one wave along it (src/cell/README.md: why not two)
  width_mm: 70
  amplitude_mm: 10
  wavelength_mm: 500
operator:
  type: joystick
  # Neutral first (contourd starts motion only once it has seen the stick in neutral), then
  # full deflection along tool +x with the enabling button held.
  script: [[0, 0, 0, false], [0.5, 1.0, 0, true]]
mode: manual
preset: paper
speed_mm_s: 100          # the speed at full deflection (contourd motion.v_max_mm_s)
duration_s: 30
seed: 1
