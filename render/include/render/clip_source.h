#pragma once
// What a path given as a clip's source (`render --source`, a job's source) shows: a video, numbered
// images, or a track to pose a rig with.

#include <string>

namespace render {

// What a path given as a clip's source is: a video (.mov, .mp4, .mkv, .avi, .m4v), numbered
// images (a folder of frame_%05d.png, or a pattern holding a '%'), or else a track.
enum class SourceKind { video, images, track };
SourceKind source_kind(const std::string& path);
// The pattern of an images source: DIR/frame_%05d.png for a folder, else the path itself.
std::string image_source_pattern(const std::string& path);

}  // namespace render
