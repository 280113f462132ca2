add_library(contourd_control STATIC
  joystick_vector.cpp
  pid.cpp
  motion_priority.cpp
  vector_integration.cpp
  control_law.cpp
  tool_pose.cpp
  blind_horizon.cpp)
contourd_room_headers(contourd_control control)
target_link_libraries(contourd_control PUBLIC contourd_vocabulary Eigen3::Eigen)
