# The virtual cell's compliant tool, its potentiometers and the physics settings (contour-cell,
# src/cell/README.md). Every key is required; units are in the key names.
#
# The dimensions are chosen so that passive compliance alone cannot follow the paper's test
# object (20 mm peak-to-peak, slopes up to 14.4 deg at a 250 mm wavelength): the stroke (+-8 mm)
# is shorter than the height change and the plate joints (+-12 deg) turn less than the slope.

tool:
  l_mid_mm: 250.0                  # Flange to plate pivot at mid stroke: the TCP's L_mid (L_MID_MM
                                   # in rapid/ContourServer.mod).
  stroke_mm: 8.0                   # The shaft travels +-8 mm from mid stroke.
  force_N: 20.0                    # Constant pneumatic force pushing the shaft out.
  angle_range_deg: 12.0            # Each plate joint (theta_x, theta_y) turns +-12 deg.
  plate_length_mm: 40.0            # Plate size along tool x ...
  plate_width_mm: 40.0             # ... and tool y.
  plate_thickness_mm: 5.0          # Pivot to the contact face.
  moving_mass_kg: 0.25             # Shaft and joint housing (moves with dz).
  plate_mass_kg: 0.03
  slide_damping_N_s_per_m: 30.0    # Air flow damping of the cylinder.
  hinge_stiffness_Nm_per_rad: 0.02 # Light springs that square the plate when it is lifted off.
  hinge_damping_Nm_s_per_rad: 0.002
  friction: 0.3                    # Sliding friction, plate on the (wooden) surface.
  collision_force_N: 200.0         # The robot's motion supervision stops it (and the run ends)
                                   # when the shaft presses the flange harder than this: the robot
                                   # drove the tool into its end stop (in normal contact: the
                                   # pneumatic 20 N plus damping).
  collision_filter_s: 0.02         # ... that force low-pass filtered first (first order), as a
                                   # controller's supervision filters its torque error: a 1 ms
                                   # impact spike of an edge does not stop the robot.

# Potentiometers -> mV (mid_mV + mV_per_unit * joint position) -> 12-bit ADC counts with Gaussian
# noise. The daemon's calibration for these channels (contour-cell --print-calibration):
#   dz       [[450, -8], [2850, 8]]      mV -> mm
#   theta_x  [[450, -12], [2850, 12]]    mV -> deg
#   theta_y  [[2850, -12], [450, 12]]    mV -> deg (this potentiometer is wired reversed)
sensors:
  adc_bits: 12
  vref_mV: 3300.0                  # in_voltage_scale = 3300 / 4096 = 0.805664062 mV per count
  noise_counts_rms: 1.0            # Gaussian noise before quantisation, counts.
  update_period_s: 0.002           # Real-time clock: the files are also rewritten this often.
  channels:
    dz:
      index: 0                     # in_voltage0_raw
      mid_mV: 1650.0
      mV_per_unit: 150.0           # mV per mm
    theta_x:
      index: 1                     # in_voltage1_raw
      mid_mV: 1650.0
      mV_per_unit: 100.0           # mV per deg
    theta_y:
      index: 2                     # in_voltage2_raw
      mid_mV: 1650.0
      mV_per_unit: -100.0          # mV per deg, reversed

physics:
  timestep_s: 0.001                # MuJoCo time step (also the lockstep clock's resolution).
  settle_s: 0.5                    # Simulated before the robot accepts a client.
  hfield_spacing_mm: 1.0           # Height-field sampling of sine and profile surfaces along x
                                   # (coarser facets make the plate hop over their edges).
  contact_time_constant_s: 0.006   # MuJoCo solref time constant of the plate's contacts: softer
                                   # than 3 ms, the plate dragged at 150 mm/s no longer chatters.
  limit_time_constant_s: 0.003     # ... of the joints' end stops.
