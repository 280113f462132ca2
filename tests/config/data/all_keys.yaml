# Every key with a value different from its default (and from the other axes), so that a test can
# tell that each one reached its field.
cycle:
  period_s: 0.004
  sync_delay_s: 0.001
  overrun_fault_streak: 7
control:
  dz:
    P: 0.5
    I: 0.1
    D: 0.05
    setpoint_mm: 1.5
    derivative_filter_s: 0.02
    integral_limit_mm: 0.8
    output_limit_mm: 4
    anti_windup: back_calculation
    tracking_time_s: 0.5
  theta_x:
    P: 0.3
    I: 0.03
    D: 0.01
    setpoint_deg: -2
    derivative_filter_s: 0.04
    integral_limit_deg: 0.6
    output_limit_deg: 1.5
    anti_windup: none
    tracking_time_s: 2
  theta_y:
    P: 0.35
    I: 0.04
    D: 0.02
    setpoint_deg: 3
    derivative_filter_s: 0.06
    integral_limit_deg: 0.7
    output_limit_deg: 2.5
    anti_windup: back_calculation
    tracking_time_s: 3
  prediction:
    enabled: false
    lag_source: configured
    lag_s: 0.6
    servo_lag_s: 0.05
    gain: 0.4
    window_mm: 90
    window_min_mm: 25
    max_samples: 12
    cubic_span_mm: 45
    horizon_start_mm: 40
    horizon_min_mm: 8
    horizon_max_mm: 120
    horizon_growth_mm_s: 15
    max_turn_deg: 9
    measured_free_scale: 1.4
    measured_stop_scale: 2.2
    max_change_error_deg: 5
    tool_stroke_mm: 9
    tool_joint_range_deg: 14
    end_stop_margin: 0.2
motion:
  mode: traded
  v_max_mm_s: 120
  dz_max_mm: 8
  theta_x_max_deg: 15
  theta_y_max_deg: 16
  joystick_deadzone: 0.1
  traded:
    take_over_below: 0.2
    hand_back_above: 0.8
  programmed:
    direction_deg: 45
    speed_mm_s: 60
joystick:
  source: script
  device: Logitech Extreme 3D
  axis_x: 2
  axis_y: 3
  invert_x: true
  invert_y: false
  enable_button: 4
  reset_button: 5
  script: [[0, 0, 0, false], [0.5, 0.25, -0.5, 1], [1.5, -1, 1, true]]
sensors:
  sysfs_root: /tmp/iio
  device: ads1115
  file_access: pread
  stuck_after_s: 1.5
  dz_range_mm: 11
  theta_range_deg: 24
  channels:
    dz:
      index: 3
      calibration: [[100, -14], [3200, 14]]
      min_mV: 50
      max_mV: 3250
    theta_x:
      index: 4
      calibration: [[200, -28], [3100, 28]]
      min_mV: 60
      max_mV: 3240
    theta_y:
      index: 5
      calibration: [[300, -27], [3000, 27]]
      min_mV: 70
      max_mV: 3230
robot:
  host: 10.0.0.2
  port: 12000
  connect_timeout_s: 0.5
  reconnect_backoff_max_s: 4
  io_timeout_s: 0.001
  max_commands_behind: 6
  interface: egm
  egm:
    port: 6600
    listen_address: 10.0.0.1
    timeout_s: 0.2
    max_seqno_gap: 9
    max_tracking_error_mm: 30
sync:
  source: robot
  timeout_s: 0.1
  gpio:
    chip: /dev/gpiochip2
    line: 17
    min_interval_s: 0.002
telemetry:
  csv_path: /tmp/run.csv
  queue_capacity: 1024
  log_level: debug
  rotate_size_mb: 0.5
  keep_files: 3
  rotate_at_start: false
hmi:
  listen: "[::1]:9090"
  token_file: /etc/contourd/hmi.token
  allowed_hosts: [cell-pc, "::1"]
  tls:
    cert_file: /etc/contourd/hmi.crt
    key_file: /etc/contourd/hmi.key
safety:
  max_step_mm: 5
  max_rotation_step_deg: 1.5
  workspace_x_mm: [-500, 400]
  workspace_y_mm: [-300, 200]
  workspace_z_mm: [-100, 50]
  elapsed_clock: robot
realtime:
  sched_fifo: false
  priority: 60
  lock_memory: false
  cpu: 1
  helper_cpus: [0, 2]
  cpu_dma_latency_us: 20
service:
  lock_file: /tmp/contourd-test.lock
test_signal:
  axis: theta_x
  amplitude: 4.0
  frequency_hz: 0.2
