include(GoogleTest)

# contourd_test(NAME SOURCES... [LIBS lib...]): one GoogleTest executable, its cases in ctest.
function(contourd_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} contourd_test_main GTest::gmock Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    CONTOURD_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CONTOURD_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

foreach(dir fakes util control prediction safety config protocol io runtime hmi daemon rapid cell
            soak bench harness fuzz layers package docs style)
  add_subdirectory(${dir})
endforeach()
