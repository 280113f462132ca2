contourd_test(daemon_test daemon_test.cpp daemon_hmi_test.cpp daemon_service_test.cpp
  service_notifier_test.cpp daemon_env.cpp
  LIBS contourd_fakes contourd_config contourd_control contourd_daemon_service THREADED)
add_dependencies(daemon_test contourd)
