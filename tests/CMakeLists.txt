include(GoogleTest)

# contourd_test(NAME SOURCES... [LIBS lib...] [THREADED]): one GoogleTest executable, its cases in
# ctest. THREADED: it runs more than one thread (devices with pump threads, fakes with server
# threads, the cycle against them, the daemon end to end), so its cases carry the label
# `threaded` and tools/test runs them again under ThreadSanitizer, building only the target
# `threaded_tests` there.
function(contourd_test name)
  cmake_parse_arguments(T "THREADED" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} contourd_test_main GTest::gmock Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    CONTOURD_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CONTOURD_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # One compiler run for up to 8 test files: each would otherwise parse GoogleTest, Eigen and
  # the rooms' headers again (about half the time of a build from scratch).
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                                           UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  if(T_THREADED)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                         PROPERTIES LABELS threaded)
    set_property(GLOBAL APPEND PROPERTY CONTOURD_THREADED_TESTS ${name})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  endif()
endfunction()

# contourd_slow(TEST...): end-to-end runs of a minute or more (the cell's experiments, the soak,
# the bench, the browser): label `slow`. tools/test --quick leaves them out, and so does the
# sanitizer stage, which runs the same programs through the shorter tests.
function(contourd_slow)
  set_tests_properties(${ARGN} PROPERTIES LABELS slow)
endfunction()

foreach(dir fakes util control prediction safety config protocol io runtime hmi daemon rapid cell
            soak bench harness fuzz layers package docs style)
  add_subdirectory(${dir})
endforeach()

# What the ThreadSanitizer stage of tools/test builds: the threaded tests and the daemon they run.
get_property(threaded GLOBAL PROPERTY CONTOURD_THREADED_TESTS)
add_custom_target(threaded_tests)
add_dependencies(threaded_tests ${threaded} contourd)
