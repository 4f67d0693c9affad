# rigmap::pipeline: the job model, the stages (fit, render, encode, check), manifests, farm
# scripts, diff orchestration and the typed options of every stage; what `rigmap` commands, job
# files and the Python module all run. No CLI11 and no printing: lines and progress go to the
# front door's pipeline::Reporter (pipeline/report.h).
file(GLOB PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_pipeline STATIC ${PIPELINE_SOURCES})
add_library(rigmap::pipeline ALIAS rigmap_pipeline)
target_include_directories(rigmap_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_pipeline PUBLIC rigmap::base rigmap::retarget rigmap::rig
  rigmap::render nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(rigmap_pipeline PUBLIC RIGMAP_VERSION="${PROJECT_VERSION}")
rigmap_warnings(rigmap_pipeline)
# Never in unity batches: the light `rigmap` links a few of these sources (the source options,
# the reporter) without the render stack, and a batch that held one of them with a stage would
# pull the renderer, OpenImageIO and OSMesa into it (tests/cli_startup_test.cpp checks).
set_target_properties(rigmap_pipeline PROPERTIES UNITY_BUILD OFF)
