# The pipeline under every front door (cli/pipeline: rigmap::pipeline).
add_subdirectory(pipeline)

# The command line, as two executables (cli/executables.h). `rigmap`, the one users run, links
# the commands that neither render nor encode (info, convert, retarget, apply, suggest, pose, rig,
# solve, export, timeline, --help, --version) without the render stack, so it starts in
# milliseconds; for the others (render, compare, sheet, demo, run, encode, eval, farm, diff) it execs
# `rigmap-render`, the whole command line, with the same argv. Thin: parse options into a
# struct, call library functions.
find_package(CLI11 REQUIRED)
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The light commands (command_groups.h marks them) and what they use, for rigmap_cli_light.
set(CLI_LIGHT_SOURCES adjust_flags.cpp app.cpp cmd_apply.cpp cmd_export.cpp cmd_export_map.cpp
  cmd_retarget.cpp cmd_rig.cpp cmd_sequence.cpp cmd_solve.cpp cmd_timeline.cpp executables.cpp
  method_flags.cpp progress.cpp source_flags.cpp)
list(TRANSFORM CLI_LIGHT_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM CLI_SOURCES ${CLI_LIGHT_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/main_render.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render_part.cpp)

# Subcommands live in libraries so that tests can call them in-process: rigmap_cli_light (no
# render stack) and rigmap_cli, every command (what the tests, benchmarks and Python link).
add_library(rigmap_cli_light STATIC ${CLI_LIGHT_SOURCES})
target_include_directories(rigmap_cli_light PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigmap_cli_light PUBLIC rigmap::pipeline CLI11::CLI11)
rigmap_warnings(rigmap_cli_light)
add_library(rigmap_cli STATIC ${CLI_SOURCES})
target_link_libraries(rigmap_cli PUBLIC rigmap_cli_light rigmap::render)
target_compile_definitions(rigmap_cli PRIVATE RIGMAP_RIG_DATA_DIR="${PROJECT_SOURCE_DIR}/rig/data")
rigmap_warnings(rigmap_cli)

# The render part: every command, with the render stack.
add_executable(rigmap_render_part main_render.cpp)
set_target_properties(rigmap_render_part PROPERTIES OUTPUT_NAME rigmap-render)
target_link_libraries(rigmap_render_part PRIVATE rigmap_cli)
rigmap_warnings(rigmap_render_part)

# The light executable, with the render part's commands in its help from the table the render
# part writes of them (render_part.h); building it builds the render part it execs.
set(RENDER_PART_TABLE ${CMAKE_CURRENT_BINARY_DIR}/render_part_commands.cpp)
add_custom_command(OUTPUT ${RENDER_PART_TABLE}
  COMMAND rigmap_render_part --write-command-table ${RENDER_PART_TABLE}
  DEPENDS rigmap_render_part
  COMMENT "Listing the render part's commands for rigmap's help")
add_executable(rigmap main.cpp render_part.cpp ${RENDER_PART_TABLE})
target_include_directories(rigmap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The light commands use the pipeline's render-free parts only (its typed options, the job
# model): with --as-needed the render stack's shared libraries that nothing here calls are not
# loaded (tests/cli_startup_test.cpp checks).
target_link_libraries(rigmap PRIVATE rigmap_cli_light)
target_link_options(rigmap PRIVATE -Wl,--as-needed)
add_dependencies(rigmap rigmap_render_part)
rigmap_warnings(rigmap)
