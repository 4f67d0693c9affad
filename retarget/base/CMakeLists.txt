# rigmap::base: the one error hierarchy, the one atomic writer, SHA-256 hashing and the
# deterministic thread pool. The standard library only; every other library links it.
file(GLOB BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_base STATIC ${BASE_SOURCES})
add_library(rigmap::base ALIAS rigmap_base)
target_include_directories(rigmap_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_base PUBLIC Threads::Threads)
rigmap_warnings(rigmap_base)
