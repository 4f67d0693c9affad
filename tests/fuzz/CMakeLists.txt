# libFuzzer targets for every reader of outside data: tests/fuzz/fuzz_<reader>.cpp -> fuzz_<reader>.
# RIGMAP_FUZZ (clang): real fuzzers, run with tests/fuzz/run_fuzz.sh (what `make fuzz` does), which
# also assembles the seed corpora. RIGMAP_FUZZ_REPLAY (any compiler; on in sanitizer builds): the
# same targets linked with replay_main.cpp instead of libFuzzer, run by ctest over the assembled
# seeds and saved findings (run_fuzz.sh --replay), so CI replays them under ASan + UBSan.

if(RIGMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RIGMAP_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # The readers themselves get coverage instrumentation and the sanitizers.
  foreach(lib rigmap_retarget rigmap_rig)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_sanitizers})
    # Anything else linking them in this build (the unit tests, rigmap) needs the runtimes too.
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endforeach()
  # The pipeline's readers (job files, which check a job's "check" block and its paths too) come
  # from the pipeline library itself, instrumented like the readers.
  foreach(lib rigmap_sequence rigmap_pipeline)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_sanitizers})
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endforeach()
endif()

file(GLOB _fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
set(_fuzz_targets)
foreach(src IN LISTS _fuzzers)
  get_filename_component(name ${src} NAME_WE)
  if(RIGMAP_FUZZ)
    add_executable(${name} ${src})
  else()
    add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  endif()
  # Sequence readers need only the sequence library; the rest need rig/ and the pipeline's readers.
  if(name MATCHES "^fuzz_(csv|livelinkface|anim|audio2face|openface|mediapipe)$")
    target_link_libraries(${name} PRIVATE rigmap::sequence)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/rig/include
      ${PROJECT_SOURCE_DIR}/cli)
  else()
    target_link_libraries(${name} PRIVATE rigmap::pipeline)
  endif()
  if(RIGMAP_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${_fuzz_sanitizers})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer ${_fuzz_sanitizers})
  endif()
  target_compile_definitions(${name} PRIVATE RIGMAP_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  rigmap_warnings(${name})
  list(APPEND _fuzz_targets ${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${_fuzz_targets})
if(NOT RIGMAP_FUZZ)
  # One ctest: every target over its seeds (tests/fuzz/corpus, tests/data, ../shared/data cut
  # short, tests/data/regress), assembled under the build folder as `make fuzz` assembles them.
  add_test(NAME FuzzReplay.EveryReaderOverItsSeedsAndSavedFindings
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${CMAKE_BINARY_DIR} --replay)
endif()
