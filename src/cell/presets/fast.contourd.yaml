# The daemon for the cell's fast preset (fast.yaml beside this file: the RAPID socket module at
# its shortest move time, 20 ms, about 50 ms from command to motion), on top of
# config/contourd.yaml and cell.contourd.yaml: the timing, per-cycle limits and gains scaled to
# the shorter cycle. The robot executes a command about three cycles after it is sent (two moves
# of look-ahead and the servo): P 0.1 stays well below the stability limit of an integrator
# behind that delay.
cycle:
  period_s: 0.020            # = robot.cycle_s of the fast preset (MOVE_TIME_MIN_S of the module)
  sync_delay_s: 0.002        # = lockstep.sensor_read_s of the fast preset
  overrun_fault_streak: 10
control:
  dz:
    output_limit_mm: 2.0     # 100 mm/s
  theta_x:
    output_limit_deg: 0.8    # 40 deg/s
  theta_y:
    output_limit_deg: 0.8
  prediction:
    servo_lag_s: 0.012       # the fast preset's servo time constant (robot.servo_lag_s)
robot:
  reconnect_backoff_max_s: 0.2
safety:
  max_step_mm: 5.0           # 250 mm/s over 20 ms: the hard cap
  max_rotation_step_deg: 0.8
