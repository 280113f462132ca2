contourd_test(timer_sync_test timer_sync_test.cpp LIBS contourd_io THREADED)
contourd_test(gpiod_sync_test gpiod_sync_test.cpp LIBS contourd_io)
contourd_test(fake_sync_test fake_sync_test.cpp LIBS contourd_fakes THREADED)
# The real GpiodSync against a scripted stand-in for libgpiod's C API, linked into the test in
# place of the library (this machine has no GPIO chip and no gpio-sim).
contourd_test(gpiod_sync_edges_test gpiod_sync_edges_test.cpp scripted_libgpiod.cpp
  LIBS contourd_io)
