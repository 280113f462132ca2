contourd_test(iio_tool_sensors_test iio_tool_sensors_test.cpp LIBS contourd_io contourd_fakes)
# Its own executable: it replaces the global operator new to count allocations.
contourd_test(iio_tool_sensors_alloc_test iio_tool_sensors_alloc_test.cpp
  LIBS contourd_io contourd_fakes)
