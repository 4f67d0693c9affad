// The flags of `render`, `compare` and `sheet` into the pipeline's typed options
// (pipeline/render_options.h).
#include "render_flags.h"

namespace cli {

void add_view_flags(CLI::App* cmd, ViewOptions& view) {
  cmd->add_option("--size", view.size, "Panel size WxH")->capture_default_str();
  cmd->add_option("--view", view.view, "front, three-quarter or profile")->capture_default_str();
  cmd->add_option("--look", view.look,
                  "studio (the lights with the rig's baked ambient occlusion, kept in "
                  "RIGMAP_CACHE_DIR when set) or flat (the lights alone)")
      ->capture_default_str();
  cmd->add_option("--gl", view.gl, "Offscreen GL: osmesa or egl")->capture_default_str();
  cmd->add_flag("--ortho", view.orthographic, "Orthographic camera");
  cmd->add_flag("--wireframe", view.wireframe, "Overlay the triangle edges");
  cmd->add_option("--data-root", view.data_root, "Folder for data: paths in rig descriptions");
}

void add_output_flags(CLI::App* cmd, OutputOptions& output) {
  cmd->add_option("-o,--output", output.out_dir, "Folder for frame_%05d.png")->required();
  cmd->add_option("--video", output.video,
                  "Also write a video: .mp4 (AAC sound) or .mov (PCM sound, plays in OpenRV)");
  cmd->add_option("--codec", output.codec, "Video codec: h264, or prores (422 HQ 10-bit, .mov)")
      ->capture_default_str()
      ->check(CLI::IsMember({"h264", "prores"}));
  cmd->add_option("--png-compression", output.png_compression, "PNG zlib level 0..9")
      ->capture_default_str()
      ->check(CLI::Range(0, 9));
  cmd->add_option("--crf", output.crf, "x264 CRF")->capture_default_str()->check(CLI::Range(0, 51));
  cmd->add_option("--preset", output.preset, "x264 preset")->capture_default_str();
  cmd->add_flag("--no-frames", output.no_frames, "Write only the video");
  cmd->add_option("--audio", output.audio,
                  "The performance's sound (WAV, .mov, ...) as the video's audio track");
  cmd->add_option("--audio-offset", output.audio_offset,
                  "Seconds from the take's first frame to the audio's start (default: by "
                  "timecode, else 0)");
  cmd->add_flag("--slate", output.review.slate,
                "Start the video with a slate (shot, date, methods, ...)");
  cmd->add_flag("--burnins", output.review.burnins,
                "Burn shot, date, methods and frame / timecode into the frames' corners");
  cmd->add_option("--shot", output.review.shot,
                  "The shot the slate and burn-ins name (default: -o's name)");
}

}  // namespace cli
