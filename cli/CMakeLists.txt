# The pipeline under every front door (cli/pipeline: rigmap::pipeline).
add_subdirectory(pipeline)

# The one executable. Thin: parse flags into the pipeline's types, call the pipeline, print.
find_package(CLI11 REQUIRED)
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# Subcommands live in a library so that tests can call them in-process.
add_library(rigmap_cli STATIC ${CLI_SOURCES})
target_include_directories(rigmap_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigmap_cli PUBLIC rigmap::pipeline CLI11::CLI11)
target_compile_definitions(rigmap_cli PRIVATE RIGMAP_RIG_DATA_DIR="${PROJECT_SOURCE_DIR}/rig/data")
rigmap_warnings(rigmap_cli)
add_executable(rigmap main.cpp)
target_link_libraries(rigmap PRIVATE rigmap_cli)
rigmap_warnings(rigmap)
