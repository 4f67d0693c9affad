#pragma once
// Contact sheets: chosen frames of a clip as captioned tiles on one image, made from tiles
// (make_contact_sheet) or collected from a clip's run (ContactSheetSink, ClipRun::sheet).

#include <cstdint>
#include <string>
#include <vector>

#include "render/frame_sink.h"
#include "render/image.h"
#include "render/svg.h"

namespace render {

struct ContactSheetOptions {
  int columns = 4;
  std::string title;  // optional line above the tiles
  std::string font;   // empty = default_font_path()
  int font_size = 14;
  Color background{0.07f, 0.07f, 0.08f};
  Color text_color{0.92f, 0.92f, 0.92f};
};

// Tiles `tiles` (all the size of the first; others are fitted) in rows of `columns`, each with
// its caption below, as a vector scene (its images point into `tiles`: keep them alive). Throws
// std::invalid_argument for a caption count mismatch, rigmap::InputError for no tiles.
VectorScene contact_sheet_scene(const std::vector<Image>& tiles,
                                const std::vector<std::string>& captions,
                                const ContactSheetOptions& options = {});
// The sheet as pixels (the scene rasterized as drawn, without supersampling).
Image make_contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& captions,
                         const ContactSheetOptions& options = {});
// Writes the sheet to `path`: a PDF (tiles embedded, captions as text) when it ends in .pdf,
// else an image in the format of its extension.
void write_contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& captions,
                         const ContactSheetOptions& options, const std::string& path);

// Collects chosen frames as tiles (caption "frame N") and writes them as one contact sheet
// (render::make_contact_sheet) when finished; writes nothing when no frame came.
class ContactSheetSink : public FrameSink {
 public:
  // `frames`: the frame numbers it keeps; empty: every frame written.
  ContactSheetSink(std::string path, std::vector<int64_t> frames, ContactSheetOptions options);
  bool wants(int64_t frame) const;
  void write(const Image& image, int64_t frame) override;
  void finish() override;
  size_t tiles() const { return tiles_.size(); }

 private:
  std::string path_;
  std::vector<int64_t> frames_;
  ContactSheetOptions options_;
  std::vector<Image> tiles_;
  std::vector<std::string> captions_;
};

}  // namespace render
