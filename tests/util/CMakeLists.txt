contourd_test(latest_value_test latest_value_test.cpp LIBS contourd_util THREADED)
contourd_test(result_test result_test.cpp LIBS contourd_util)
