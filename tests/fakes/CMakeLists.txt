# Fakes that stand in for the robot and the devices in tests: real sockets and real files.
add_library(contourd_fakes STATIC
  fake_robot_server.cpp
  fake_egm_robot.cpp
  sysfs_tree.cpp
  fake_sync.cpp
  daemon_process.cpp)
target_include_directories(contourd_fakes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(contourd_fakes
  PUBLIC contourd_protocol contourd_protocol_egm_pb contourd_io Threads::Threads
  PRIVATE Boost::boost)
target_compile_definitions(contourd_fakes PUBLIC CONTOURD_BINARY_DIR="${CMAKE_BINARY_DIR}")
