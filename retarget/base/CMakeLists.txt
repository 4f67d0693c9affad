# rigmap::base: the one error hierarchy and the one atomic writer. The standard library only;
# every other module links it.
add_library(rigmap_base STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/atomic_file.cpp)
add_library(rigmap::base ALIAS rigmap_base)
target_include_directories(rigmap_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
rigmap_warnings(rigmap_base)
