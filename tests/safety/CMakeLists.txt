contourd_test(safety_test command_limiter_test.cpp step_time_test.cpp workspace_box_test.cpp
  LIBS contourd_safety)
# WorkspaceBox is private to the safety room.
target_include_directories(safety_test PRIVATE ${CMAKE_SOURCE_DIR}/src/safety)
