add_executable(contourd main.cpp options.cpp devices.cpp signals.cpp)
target_compile_definitions(contourd PRIVATE CONTOURD_VERSION="${PROJECT_VERSION}")
target_link_libraries(contourd PRIVATE contourd_runtime contourd_hmi contourd_config contourd_io
                                       spdlog::spdlog)
