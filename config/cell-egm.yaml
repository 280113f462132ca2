# Virtual cell preset "low_latency": a robot-clocked external guidance interface (EGM: a 4 ms
# cycle, tens of ms of lag). The RAPID socket module takes move times of 20 ms and more, so no
# socket program runs this preset: it needs EGM (issue 13), and until then contour-cell refuses
# it. For the fastest socket cycle use preset "fast" (20 ms). src/cell/README.md. Every key is
# required.

robot:
  interface: egm               # socket | egm
  cycle_s: 0.004               # Nominal cycle: the daemon's cycle.period_s.
  lookahead_moves: 2           # The controller buffers 2 moves ahead.
  servo_lag:
    model: first_order         # first_order | delay
    time_s: 0.012              # Servo time constant behind the planned path.
  move_time_jitter_s: 0.0005   # Up to 0.5 ms extra per move, seeded.

lockstep:
  sensor_read_s: 0.001         # The daemon's cycle.sync_delay_s.
  command_arrival_s: 0.002     # Its command reaches the robot 1 ms after reading.
  wall_timeout_s: 5.0
