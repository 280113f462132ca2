contourd_test(test_asio_robot_link test_asio_robot_link.cpp LIBS contourd_io contourd_fakes)
contourd_test(test_robot_sync test_robot_sync.cpp LIBS contourd_io contourd_fakes)
# Its own executable: it replaces the global operator new to count allocations.
contourd_test(test_asio_robot_link_alloc test_asio_robot_link_alloc.cpp
  LIBS contourd_io contourd_fakes)
contourd_test(test_egm_robot_link test_egm_robot_link.cpp
  LIBS contourd_io contourd_runtime contourd_fakes)
# Its own executable: it replaces malloc and friends to count heap calls.
contourd_test(test_egm_robot_link_alloc test_egm_robot_link_alloc.cpp
  LIBS contourd_io contourd_runtime contourd_fakes)
