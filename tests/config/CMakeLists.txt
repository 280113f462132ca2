contourd_test(config_loader_test
  loader_values_test.cpp
  loader_errors_test.cpp
  loader_layers_test.cpp
  LIBS contourd_config yaml-cpp)
