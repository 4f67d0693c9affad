# rigmap::sequence: the Sequence (frames x channels, frame numbers, validity, fps), its file
# formats (CSV, Live Link Face, Maya .anim) and channel names across conventions. Eigen and
# rigmap::base only: the solvers use it, and so does rig/ (a Sequence is what drives a rig).
file(GLOB SEQUENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_sequence STATIC ${SEQUENCE_SOURCES})
add_library(rigmap::sequence ALIAS rigmap_sequence)
target_include_directories(rigmap_sequence PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_sequence PUBLIC rigmap::base Eigen3::Eigen)
rigmap_warnings(rigmap_sequence)
