# libFuzzer targets for every reader of outside data: tests/fuzz/fuzz_<reader>.cpp -> fuzz_<reader>.
# Built when the project is configured with clang and -DRIGMAP_FUZZ=ON; run them with
# tests/fuzz/run_fuzz.sh (what `make fuzz` does), which also assembles the seed corpora.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RIGMAP_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(CLI11 REQUIRED)

set(_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# The readers themselves get coverage instrumentation and the sanitizers.
foreach(lib rigmap_retarget rigmap_rig)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_sanitizers})
  # Anything else linking them in this build (the unit tests, rigmap) needs the runtimes too.
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()

# The cli/ readers (job files, which check a job's "check" block and its paths too) come from
# the cli library itself, instrumented like the readers.
foreach(lib rigmap_sequence rigmap_cli)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_sanitizers})
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()

file(GLOB _fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
set(_fuzz_targets)
foreach(src IN LISTS _fuzzers)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # Sequence readers need only the sequence library; the rest need rig/ and the cli/ readers.
  if(name MATCHES "^fuzz_(csv|livelinkface|anim|audio2face|openface|mediapipe)$")
    target_link_libraries(${name} PRIVATE rigmap::sequence)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/rig/include
      ${PROJECT_SOURCE_DIR}/cli)
  else()
    target_link_libraries(${name} PRIVATE rigmap_cli)
  endif()
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${_fuzz_sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${_fuzz_sanitizers})
  target_compile_definitions(${name} PRIVATE RIGMAP_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  list(APPEND _fuzz_targets ${name})
endforeach()
add_custom_target(fuzzers DEPENDS ${_fuzz_targets})
