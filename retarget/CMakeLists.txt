add_subdirectory(base)
add_subdirectory(sequence)

# rigmap::retarget: kernels and feature maps, graphs, solvers, selection, suggestion, metrics.
# Eigen (and the sequences it fits); nlohmann_json privately, for the model file.
file(GLOB RETARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_retarget STATIC ${RETARGET_SOURCES})
add_library(rigmap::retarget ALIAS rigmap_retarget)
target_include_directories(rigmap_retarget PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_retarget PUBLIC rigmap::sequence Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
rigmap_warnings(rigmap_retarget)
