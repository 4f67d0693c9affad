# rigmap::rig: rig description, evaluation on OpenMesh, importers, built-in faces.
# OpenMesh ships no CMake version file; find its config by name and use its targets.
find_package(OpenMesh REQUIRED NAMES OpenMesh)
# Debian ships tinygltf as a shared library (libtinygltf.so, README.Debian): link it and include
# <tiny_gltf.h> without TINYGLTF_IMPLEMENTATION (no stb needed on our side).
find_package(TinyGLTF REQUIRED)
# xxHash (libxxhash-dev) names the rig cache files by the contents of their inputs.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
file(GLOB RIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_rig STATIC ${RIG_SOURCES})
add_library(rigmap::rig ALIAS rigmap_rig)
target_include_directories(rigmap_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_rig PUBLIC rigmap::base rigmap::sequence Eigen3::Eigen OpenMeshCore
  PRIVATE nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF PkgConfig::XXHASH Threads::Threads
  OpenMeshTools)
target_compile_definitions(rigmap_rig PUBLIC _USE_MATH_DEFINES
  RIGMAP_RIG_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# gcc 12 flags OpenMesh's own PropertyT::push_back (it appends a value-initialised Vec3f) as
# maybe-uninitialized when it is inlined into code that adds vertices to a rig::TriMesh; every
# target that includes rig/mesh.h sees it, so the suppression is public.
target_compile_options(rigmap_rig PUBLIC $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
rigmap_warnings(rigmap_rig)
