contourd_test(asio_robot_link_test asio_robot_link_test.cpp LIBS contourd_io contourd_fakes THREADED)
contourd_test(robot_sync_test robot_sync_test.cpp LIBS contourd_io contourd_fakes THREADED)
# Its own executable: it replaces the global operator new to count allocations.
contourd_test(asio_robot_link_alloc_test asio_robot_link_alloc_test.cpp
  LIBS contourd_io contourd_fakes THREADED)
contourd_test(egm_robot_link_test egm_robot_link_test.cpp
  LIBS contourd_io contourd_runtime contourd_fakes THREADED)
# Its own executable: it replaces malloc and friends to count heap calls.
contourd_test(egm_robot_link_alloc_test egm_robot_link_alloc_test.cpp
  LIBS contourd_io contourd_runtime contourd_fakes THREADED)
