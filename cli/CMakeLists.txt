# The one executable. Thin: parse options into a struct, call library functions.
find_package(CLI11 REQUIRED)
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# Subcommands live in a library so that tests can call them in-process.
add_library(rigmap_cli STATIC ${CLI_SOURCES})
target_include_directories(rigmap_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigmap_cli PUBLIC rigmap::retarget rigmap::rig rigmap::render CLI11::CLI11
  nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(rigmap_cli PUBLIC RIGMAP_VERSION="${PROJECT_VERSION}"
  PRIVATE RIGMAP_RIG_DATA_DIR="${PROJECT_SOURCE_DIR}/rig/data")
rigmap_warnings(rigmap_cli)
add_executable(rigmap main.cpp)
target_link_libraries(rigmap PRIVATE rigmap_cli)
rigmap_warnings(rigmap)
