find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Python3 COMPONENTS Interpreter)

# The Khronos glTF-Validator (npm gltf-validator) that the glTF export tests run with Debian's
# node: `make test` installs it into RIGMAP_GLTF_VALIDATOR_DIR and sets
# RIGMAP_REQUIRE_GLTF_VALIDATOR, so the tests fail rather than skip when it is missing there.
find_program(RIGMAP_NODE node PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RIGMAP_NODE)
  set(RIGMAP_NODE /usr/bin/node)
endif()
set(RIGMAP_GLTF_VALIDATOR_DIR "${CMAKE_BINARY_DIR}/gltf-validator" CACHE PATH
  "Folder whose node_modules holds gltf-validator (make test installs it there)")
option(RIGMAP_REQUIRE_GLTF_VALIDATOR "Fail (not skip) the glTF validation tests without it" OFF)
if(RIGMAP_REQUIRE_GLTF_VALIDATOR)
  set(_require_validator 1)
else()
  set(_require_validator 0)
endif()

# One test executable per module area: tests/<area>_*.cpp -> rigmap_tests_<area>.
set(_areas base retarget rig render cli)
set(_libs_base rigmap::base)
set(_libs_retarget rigmap::retarget)
set(_libs_rig rigmap::rig rigmap::retarget)
set(_libs_render rigmap::render)
set(_libs_cli rigmap_cli)
foreach(area IN LISTS _areas)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}_*.cpp)
  if(NOT _srcs)
    continue()
  endif()
  add_executable(rigmap_tests_${area} ${_srcs})
  target_link_libraries(rigmap_tests_${area} PRIVATE ${_libs_${area}} GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json)
  target_include_directories(rigmap_tests_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(rigmap_tests_${area} PRIVATE
    RIGMAP_SHARED_DATA="${RIGMAP_SHARED_DATA}"
    RIGMAP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    RIGMAP_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/golden"
    RIGMAP_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output"
    RIGMAP_PYTHON="${Python3_EXECUTABLE}"
    RIGMAP_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    RIGMAP_EXE="$<TARGET_FILE:rigmap>"
    RIGMAP_NODE="${RIGMAP_NODE}"
    RIGMAP_GLTF_VALIDATOR_DIR="${RIGMAP_GLTF_VALIDATOR_DIR}"
    RIGMAP_REQUIRE_GLTF_VALIDATOR=${_require_validator})
  add_dependencies(rigmap_tests_${area} rigmap)
  rigmap_warnings(rigmap_tests_${area})
  gtest_discover_tests(rigmap_tests_${area} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Benchmarks: tests/bench/bench_<name>.cpp -> bench_<name>; they print their figures.
if(RIGMAP_BUILD_BENCH)
  find_package(benchmark)
  file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  foreach(src IN LISTS _benches)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE rigmap_cli)
    if(benchmark_FOUND)
      target_link_libraries(${name} PRIVATE benchmark::benchmark)
    endif()
    target_compile_definitions(${name} PRIVATE RIGMAP_SHARED_DATA="${RIGMAP_SHARED_DATA}"
      RIGMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    rigmap_warnings(${name})
  endforeach()
endif()
if(RIGMAP_FUZZ OR RIGMAP_FUZZ_REPLAY)
  add_subdirectory(fuzz)
endif()

# The Python module's tests (tests/python/test_*.py, pytest), one ctest per file, run with the
# interpreter the module is built for; they compare the module with the built `rigmap`.
if(TARGET rigmap_python)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE _pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(_pytest_missing)
    message(STATUS "rigmap: the Python module's tests need python3-pytest and python3-numpy "
                   "for ${Python3_EXECUTABLE} (make deps)")
  else()
    file(GLOB _pytests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    foreach(test_file IN LISTS _pytests)
      get_filename_component(name ${test_file} NAME_WE)
      add_test(NAME python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
      set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
        "PYTHONPATH=$<TARGET_FILE_DIR:rigmap_python>;RIGMAP_EXE=$<TARGET_FILE:rigmap>;RIGMAP_SHARED_DATA=${RIGMAP_SHARED_DATA};RIGMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    endforeach()
  endif()
endif()
