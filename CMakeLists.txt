cmake_minimum_required(VERSION 3.20)
project(rigmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIGMAP_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(RIGMAP_BUILD_TESTS "Build the tests" ON)
option(RIGMAP_BUILD_BENCH "Build the benchmarks" ON)
option(RIGMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIGMAP_FUZZ "Build the libFuzzer targets (clang; `make fuzz`)" OFF)
option(RIGMAP_FUZZ_REPLAY "Build the fuzz targets as replayers of their seeds, a ctest"
       ${RIGMAP_SANITIZE})
option(RIGMAP_PYTHON "Build the Python module (python/) when pybind11 is found" ON)

# Real data beside the checkout (tests skip when it is missing).
set(RIGMAP_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "Path to shared/data")
set(RIGMAP_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf" CACHE FILEPATH "TrueType font for captions")

function(rigmap_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(RIGMAP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(RIGMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The Python module `rigmap` (python/): built when pybind11 and Python's headers are found, for
# Debian's interpreter by default (python3-numpy, python3-pytest and pybind11-dev are built for
# it; a pyenv `python3` earlier on PATH is not). Not in a sanitizer build: an ASan-built extension
# needs libasan preloaded into python, so `make test-asan` leaves the module and its tests out;
# nor in the fuzz build, which builds only the fuzzers.
set(RIGMAP_BUILD_PYTHON OFF)
if(RIGMAP_PYTHON AND NOT RIGMAP_SANITIZE AND NOT RIGMAP_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python3_Development.Module_FOUND AND pybind11_FOUND)
    set(RIGMAP_BUILD_PYTHON ON)
    # The libraries are linked into the module (a shared object).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "rigmap: no Python module (needs pybind11-dev and python3-dev: make deps)")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# Unity batches for the libraries and the command line (`make demo` and `make test-asan` use
# them): each batch of 8 sources is one translation unit, so Eigen, nlohmann-json and CLI11 are
# parsed once per batch instead of once per file, about half the CPU time of a clean build. Tests
# and the Python module stay one file per unit. Off by default: an incremental build recompiles a
# whole batch for a one-file change.
option(RIGMAP_UNITY_BUILD "Build the libraries and the CLI in unity batches" OFF)
if(RIGMAP_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
  # In a batch, a class of one source holding a member of another source's anonymous-namespace
  # type draws -Wsubobject-linkage, although each source compiles cleanly alone.
  add_compile_options(-Wno-subobject-linkage)
endif()
add_subdirectory(retarget)
add_subdirectory(rig)
add_subdirectory(render)
add_subdirectory(cli)
set(CMAKE_UNITY_BUILD OFF)
if(RIGMAP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(RIGMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
