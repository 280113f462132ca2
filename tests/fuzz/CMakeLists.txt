# Fuzz targets for the protocol decoders and the config loader.
# CONTOURD_FUZZ=ON (Clang only): libFuzzer executables fuzz_status_decoder and fuzz_config_loader,
#   with the libraries they test instrumented for coverage, ASan and UBSan; tools/fuzz runs them.
# CONTOURD_FUZZ=OFF: the same targets linked with corpus_replay.cpp and run by ctest on the seed
#   corpus, so that every build checks the properties on every saved input.
set(fuzz_status_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/status)
set(fuzz_config_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/config)
set(fuzz_egm_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/egm)

if(CONTOURD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CONTOURD_FUZZ=ON needs Clang (libFuzzer); the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID}. Configure with CXX=clang++-14, or see tools/fuzz.")
  endif()
  if(CONTOURD_SANITIZE MATCHES "thread")
    message(FATAL_ERROR "CONTOURD_FUZZ=ON builds with ASan + UBSan; it cannot be combined with "
                        "CONTOURD_SANITIZE=${CONTOURD_SANITIZE}.")
  endif()
  # -fno-sanitize-recover: a UBSan finding aborts, so libFuzzer reports it as a crash.
  set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  # The code under test needs coverage feedback and the sanitizers too, not only the harness
  # (contourd_yaml and contourd_control because contourd_config links them). The link option is
  # INTERFACE so that anything else linking these libraries still links.
  foreach(lib contourd_protocol contourd_config contourd_yaml contourd_control)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endforeach()

  function(contourd_fuzz_target name)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ${ARGN})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endfunction()
  contourd_fuzz_target(fuzz_status_decoder contourd_protocol)
  contourd_fuzz_target(fuzz_config_loader contourd_config)
  contourd_fuzz_target(fuzz_egm_decoder contourd_protocol contourd_protocol_egm_pb)
  target_include_directories(fuzz_egm_decoder PRIVATE ${CMAKE_SOURCE_DIR}/tests/protocol)
else()
  function(contourd_fuzz_replay name)
    add_executable(${name}_replay ${name}.cpp corpus_replay.cpp)
    target_link_libraries(${name}_replay PRIVATE ${ARGN})
    set_target_properties(${name}_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                    ${CMAKE_BINARY_DIR}/tests)
  endfunction()
  contourd_fuzz_replay(fuzz_status_decoder contourd_protocol)
  contourd_fuzz_replay(fuzz_config_loader contourd_config)
  contourd_fuzz_replay(fuzz_egm_decoder contourd_protocol contourd_protocol_egm_pb)
  target_include_directories(fuzz_egm_decoder_replay PRIVATE ${CMAKE_SOURCE_DIR}/tests/protocol)
  add_test(NAME fuzz.egm_corpus_replay COMMAND fuzz_egm_decoder_replay ${fuzz_egm_corpus})
  add_test(NAME fuzz.status_corpus_replay COMMAND fuzz_status_decoder_replay ${fuzz_status_corpus})
  # The shipped configuration is a seed too; it is replayed from config/ rather than copied here.
  add_test(NAME fuzz.config_corpus_replay
           COMMAND fuzz_config_loader_replay ${fuzz_config_corpus}
                   ${CMAKE_SOURCE_DIR}/config/contourd.yaml)
endif()
