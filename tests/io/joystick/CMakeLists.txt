contourd_test(sdl_joystick_test
  joystick_script_test.cpp script_pacer_test.cpp sdl_joystick_test.cpp
  sdl_joystick_script_test.cpp
  LIBS contourd_io SDL2::SDL2 THREADED)
# Its own executable: it replaces the global operator new to count allocations.
contourd_test(sdl_joystick_alloc_test sdl_joystick_alloc_test.cpp
  LIBS contourd_io contourd_fakes SDL2::SDL2 THREADED)
# SdlVirtualJoystick (plugging sticks) is private to the io room.
target_include_directories(sdl_joystick_test PRIVATE ${CMAKE_SOURCE_DIR}/src/io)
target_include_directories(sdl_joystick_alloc_test PRIVATE ${CMAKE_SOURCE_DIR}/src/io)
