# Device implementations behind the interfaces in include/contourd/io/.
add_library(contourd_io STATIC
  asio_robot_link.cpp
  egm_robot_link.cpp
  stamped_receive.cpp
  robot_sync.cpp
  timer_sync.cpp
  gpiod_sync.cpp
  iio_tool_sensors.cpp
  sdl_joystick.cpp
  tool_sensors.cpp)
contourd_room_headers(contourd_io io)
target_link_libraries(contourd_io
  PUBLIC contourd_protocol contourd_util contourd_vocabulary Threads::Threads
  PRIVATE Boost::boost SDL2::SDL2 PkgConfig::GPIOD spdlog::spdlog)
