# rigmap::render: offscreen GL (OSMesa / EGL), renderer, compositor, image and video sinks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# PDF figures: cairo's PDF surface, its text through cairo-ft (FreeType, as render/text.h's).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-ft freetype2)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale libswresample)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4, which is not installed: strip it.
foreach(_t OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_t})
    get_target_property(_inc ${_t} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc)
      list(FILTER _inc EXCLUDE REGEX "opencv4")
      set_target_properties(${_t} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_inc}")
    endif()
  endif()
endforeach()

file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rigmap_render STATIC ${RENDER_SOURCES})
# The occlusion bake's small vector helpers (dot, cross, kPi) stay out of unity batches.
set_source_files_properties(src/occlusion.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Timecodes (timeline.cpp) are the one piece of the renderer the light `rigmap` links (`rigmap
# timeline`): in a batch they would pull the renderer, OpenImageIO and OSMesa into it.
set_source_files_properties(src/timeline.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_library(rigmap::render ALIAS rigmap_render)
target_include_directories(rigmap_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rigmap_render PUBLIC rigmap::base rigmap::rig
  PRIVATE nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO PkgConfig::OSMESA PkgConfig::EGL PkgConfig::CAIRO PkgConfig::FFMPEG Threads::Threads)
target_compile_definitions(rigmap_render PRIVATE RIGMAP_DEFAULT_FONT="${RIGMAP_FONT}")
rigmap_warnings(rigmap_render)
