# contourd configuration for the virtual cell's egm preset (config/cell-egm.yaml: the IRC5 running
# rapid/ContourEGM.mod, Externally Guided Motion: an EgmRobot every 4 ms, about 58 ms from a
# reference to motion). config/cell-contourd-fast.yaml with the EGM interface, and the timing,
# per-cycle limits and gains scaled to the 4 ms cycle; every key is documented in
# config/contourd.yaml. tools/run-scenario rewrites sensors.sysfs_root, robot.port,
# robot.egm.port, telemetry.csv_path, the mode, speeds and joystick script.

cycle:
  period_s: 0.004            # = robot.cycle_s of the egm preset (the module's SAMPLE_RATE_MS)
  sync_delay_s: 0.001        # = lockstep.sensor_read_s of the egm preset
  overrun_fault_streak: 25   # 100 ms

# A reference reaches the TCP about 15 cycles after it is sent (EGM's dead time and filter): an
# integrator behind that delay is stable below a gain of about 0.1 per cycle. P 0.02 per 4 ms is
# the fast preset's 0.1 per 20 ms: the same gain per second, a fifth of the limit.
control:
  dz:
    P: 0.02
    I: 0.0
    D: 0.0
    setpoint_mm: 0.0
    derivative_filter_s: 0.0
    integral_limit_mm: 0.0
    output_limit_mm: 0.4       # 100 mm/s, as the fast preset's 2 mm per 20 ms
    anti_windup: conditional_integration
    tracking_time_s: 1.0
  theta_x:
    P: 0.02
    I: 0.0
    D: 0.0
    setpoint_deg: 0.0
    derivative_filter_s: 0.0
    integral_limit_deg: 0.0
    output_limit_deg: 0.16     # 40 deg/s, as 0.8 deg per 20 ms
    anti_windup: conditional_integration
    tracking_time_s: 1.0
  theta_y:
    P: 0.02
    I: 0.0
    D: 0.0
    setpoint_deg: 0.0
    derivative_filter_s: 0.0
    integral_limit_deg: 0.0
    output_limit_deg: 0.16     # 40 deg/s, as 0.8 deg per 20 ms
    anti_windup: conditional_integration
    tracking_time_s: 1.0

motion:
  mode: programmed
  v_max_mm_s: 100.0
  dz_max_mm: 3.0             # tangential motion stops well before the 8 mm end of stroke ...
  theta_x_max_deg: 5.0       # ... and the 12 deg joint limits
  theta_y_max_deg: 5.0
  joystick_deadzone: 0.05
  traded:
    take_over_below: 0.3
    hand_back_above: 0.7
  programmed:
    direction_deg: 0.0       # along the object (tool +x)
    speed_mm_s: 75.0

joystick:
  source: script
  device: 0
  axis_x: 0
  axis_y: 1
  invert_x: false
  invert_y: false
  enable_button: 0
  reset_button: 1
  script: [[0, 0, 0, false]]

sensors:
  sysfs_root: /tmp/contour-cell/sysfs  # contour-cell --sysfs-dir
  device: contour-cell-adc
  stuck_after_s: 2.0
  dz_range_mm: 9.0           # beyond the 8 mm stroke: the reading cannot be right
  theta_range_deg: 13.0      # beyond the 12 deg joint range
  # contour-cell --print-calibration
  channels:
    dz:
      index: 0
      calibration: [[450, -8], [2850, 8]]
      min_mV: 0.0
      max_mV: 3300.0
    theta_x:
      index: 1
      calibration: [[450, -12], [2850, 12]]
      min_mV: 0.0
      max_mV: 3300.0
    theta_y:
      index: 2
      calibration: [[2850, -12], [450, 12]]  # this potentiometer is wired reversed
      min_mV: 0.0
      max_mV: 3300.0

robot:
  host: 127.0.0.1
  port: 11020                # (the socket interface's; unused with EGM)
  connect_timeout_s: 1.0
  reconnect_backoff_max_s: 0.2
  io_timeout_s: 0.002
  max_commands_behind: 3
  interface: egm
  egm:
    port: 6510               # contour-cell --egm-port
    timeout_s: 0.1           # the module's COMM_TIMEOUT_S
    max_seqno_gap: 5
    max_tracking_error_mm: 50

sync:
  source: robot              # each EgmRobot is the sync
  timeout_s: 0.5
  gpio:
    chip: gpiochip0
    line: 0
    min_interval_s: 0.0

telemetry:
  csv_path: contourd.csv
  queue_capacity: 4096
  log_level: info

hmi:
  listen: ""                 # no page in scenario runs (tools/demo --live turns it on)
  token_file: ""

service:
  lock_file: ""              # scenario runs: tools/harness sets one in the run's directory

safety:
  max_step_mm: 1.0           # 250 mm/s over 4 ms, the socket module's MAX_SPEED_MM_S
  max_rotation_step_deg: 0.16  # both axes at once: 0.23 deg in 4 ms, 57 deg/s, within the
                             # socket module's MAX_ROTATION_SPEED_DEG_S (60 deg/s)
  workspace_x_mm: [-1000.0, 1000.0]
  workspace_y_mm: [-1000.0, 1000.0]
  workspace_z_mm: [-300.0, 300.0]

realtime:
  sched_fifo: false          # the virtual cell runs beside the daemon on one machine
  priority: 80
  lock_memory: false
  cpu: -1
