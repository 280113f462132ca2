contourd_test(control_test
  conventions_test.cpp
  joystick_vector_test.cpp
  pid_test.cpp
  motion_priority_test.cpp
  vector_integration_test.cpp
  control_law_test.cpp
  tool_pose_test.cpp
  blind_horizon_test.cpp
  LIBS contourd_control)
