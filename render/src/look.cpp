#include "render/look.h"

#include "base/error.h"

namespace render {

LookStyle parse_look_style(const std::string& name) {
  if (name == "flat") return LookStyle::flat;
  if (name == "studio") return LookStyle::studio;
  throw rigmap::InputError("unknown look '" + name + "': expected studio or flat");
}

Look studio_look() {
  Look look;
  look.studio = true;
  return look;
}

Look look_of(LookStyle style) { return style == LookStyle::studio ? studio_look() : Look{}; }

}  // namespace render
