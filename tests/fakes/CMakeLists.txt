add_library(contourd_failure_context STATIC failure_context.cpp)
target_include_directories(contourd_failure_context PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Fakes that stand in for the robot and the devices in tests: real sockets and real files.
add_library(contourd_fakes STATIC
  fake_robot_server.cpp
  fake_egm_robot.cpp
  sysfs_tree.cpp
  fake_sync.cpp
  daemon_process.cpp)
target_include_directories(contourd_fakes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(contourd_fakes
  PUBLIC contourd_protocol contourd_protocol_egm_pb contourd_io contourd_failure_context GTest::gtest Threads::Threads
  PRIVATE Boost::boost)
target_compile_definitions(contourd_fakes PUBLIC CONTOURD_BINARY_DIR="${CMAKE_BINARY_DIR}")

# main() of every test executable (tests/CMakeLists.txt, contourd_test): GoogleTest's, with the
# machine's load printed after a failed test.
add_library(contourd_test_main STATIC gtest_main.cpp)
target_link_libraries(contourd_test_main PUBLIC contourd_failure_context GTest::gtest)
