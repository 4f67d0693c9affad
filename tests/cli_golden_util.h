#pragma once
// A frame a command wrote, checked against its golden (golden/NAME.png + NAME.json;
// render/golden.h): exact pixels on the renderer that recorded it, the loose tier elsewhere;
// RIGMAP_UPDATE_GOLDEN=1 rewrites it when it fails or is missing.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "render/gl_context.h"
#include "render/golden.h"
#include "render/image_io.h"

namespace cli_test {

// The renderer the commands draw with (OSMesa, as they default to).
inline std::string osmesa_renderer() {
  static const std::string name = render::GlContext(render::GlBackend::osmesa).renderer_string();
  return name;
}

inline void expect_frame_golden(const std::string& frame_png, const std::string& name,
                                const std::string& made_by) {
  render::GoldenOptions options;
  options.golden_dir = RIGMAP_GOLDEN_DIR;
  options.output_dir = std::string(RIGMAP_TEST_OUTPUT) + "/cli/golden";
  options.renderer = osmesa_renderer();
  options.made_by = made_by;
  options.update = render::golden_update_requested();
  const render::GoldenResult result =
      render::check_golden(render::read_image(frame_png), name, options);
  EXPECT_TRUE(result.passed) << result.message;
  if (result.updated) std::printf("[ golden   ] %s\n", result.message.c_str());
}

}  // namespace cli_test
