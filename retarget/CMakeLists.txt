add_subdirectory(base)

# rigmap::retarget: sequences and their formats, kernels, graphs, solvers. Eigen only.
file(GLOB RETARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_retarget STATIC ${RETARGET_SOURCES})
add_library(rigmap::retarget ALIAS rigmap_retarget)
target_include_directories(rigmap_retarget PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_retarget PUBLIC rigmap::base Eigen3::Eigen)
rigmap_warnings(rigmap_retarget)
