contourd_test(control_test
  conventions_test.cpp
  joystick_vector_test.cpp
  pid_test.cpp
  motion_priority_test.cpp
  vector_integration_test.cpp
  control_law_test.cpp
  tool_pose_test.cpp
  surface_fit_test.cpp
  LIBS contourd_control)
# Its own executable: it replaces malloc and friends to count heap calls.
contourd_test(surface_fit_alloc_test surface_fit_alloc_test.cpp LIBS contourd_control contourd_fakes)
