contourd_test(daemon_test daemon_test.cpp daemon_hmi_test.cpp daemon_env.cpp
  LIBS contourd_fakes contourd_config contourd_control)
add_dependencies(daemon_test contourd)
