#pragma once
// Where rigmap's two executables are. `rigmap` (cli/main.cpp) runs the commands that neither
// render nor encode itself, without loading the render stack (OpenImageIO, OSMesa, EGL, FFmpeg:
// some 270 shared libraries on Debian, 0.4 s before main), and execs `rigmap-render`
// (cli/main_render.cpp), the whole command line, for the others; both sit in one folder.

#include <string>

namespace cli {

// The file name of the render part, beside `rigmap`.
inline constexpr const char* kRenderPartName = "rigmap-render";

// The running executable by absolute path (/proc/self/exe); "" when the system does not say.
std::string this_executable();

// The render part beside the running executable.
std::string render_part_executable();

// The `rigmap` a user runs, for scripts that run it again (farm): this executable, or, when it is
// the render part, the `rigmap` beside it where there is one. "" when the system does not say.
std::string rigmap_executable();

}  // namespace cli
