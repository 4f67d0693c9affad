#pragma once
// A review clip's slate and burn-ins, typed: what a job's render.slate / render.burnins, the
// commands' --slate / --burnins / --shot and rigmap.Comparison's slate / burnins / shot set.

#include <string>
#include <vector>

namespace pipeline {

struct ReviewOptions {
  // slate: a first frame naming the clip (before the video's frames); burnins: text in the
  // frame's corners. Both off by default.
  bool slate = false, burnins = false;
  // shot "": the clip's own name (ReviewSubject::shot, else "rigmap"); date "": today (UTC, or
  // SOURCE_DATE_EPOCH's).
  std::string shot, version, date, notes;
  // The burn-ins' corners (top left, top right, bottom left, bottom right), with {fields}.
  std::vector<std::string> corners = {"{shot} {version}", "{date}", "{methods}",
                                      "{frame}  {timecode}"};
};

// What a clip shows, as the slate and burn-ins name it: the shot when ReviewOptions::shot is ""
// (a job file's name, a command's output folder), the source, the character, the methods'
// captions.
struct ReviewSubject {
  std::string shot, source, character;
  std::vector<std::string> methods;
};

}  // namespace pipeline
