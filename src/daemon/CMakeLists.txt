# The systemd side of the process (notification, watchdog, the single-instance lock): a library
# of its own so that its tests drive it without the whole daemon.
add_library(contourd_daemon_service STATIC systemd_notify.cpp service_notifier.cpp
                                           instance_lock.cpp)
target_include_directories(contourd_daemon_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(contourd_daemon_service PUBLIC contourd_runtime spdlog::spdlog
                                                     Threads::Threads)

add_executable(contourd main.cpp options.cpp devices.cpp signals.cpp)
target_compile_definitions(contourd PRIVATE CONTOURD_VERSION="${PROJECT_VERSION}")
target_link_libraries(contourd PRIVATE contourd_daemon_service contourd_runtime contourd_hmi
                                       contourd_config contourd_io spdlog::spdlog)
install(TARGETS contourd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT contourd)
