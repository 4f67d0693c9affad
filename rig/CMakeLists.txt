# rigmap::rig: rig description, evaluation on OpenMesh, importers, built-in faces.
# OpenMesh ships no CMake version file; find its config by name and use its targets.
find_package(OpenMesh REQUIRED NAMES OpenMesh)
file(GLOB RIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_rig STATIC ${RIG_SOURCES})
add_library(rigmap::rig ALIAS rigmap_rig)
target_include_directories(rigmap_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_rig PUBLIC Eigen3::Eigen OpenMeshCore PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(rigmap_rig PUBLIC _USE_MATH_DEFINES)
rigmap_warnings(rigmap_rig)
