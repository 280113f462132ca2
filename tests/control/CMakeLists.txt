contourd_test(control_test
  conventions_test.cpp
  joystick_vector_test.cpp
  pid_test.cpp
  motion_priority_test.cpp
  vector_integration_test.cpp
  control_law_test.cpp
  tool_pose_test.cpp
  surface_fit_test.cpp
  command_chain_test.cpp
  lag_estimate_test.cpp
  tool_predictor_test.cpp
  blind_horizon_test.cpp
  planner_track_test.cpp
  LIBS contourd_control)
# Its own executable: it replaces malloc and friends to count heap calls.
contourd_test(prediction_alloc_test prediction_alloc_test.cpp LIBS contourd_control contourd_fakes)
