#include "sequence/channel_names.h"

#include <algorithm>
#include <cctype>
#include <unordered_map>

namespace retarget {

namespace {

bool is_lower(char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); }
bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_separator(char c) { return c == '_' || c == '-' || c == ' '; }

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::string lower_alnum(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (is_separator(c)) continue;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

}  // namespace

std::string canonical_channel_name(const std::string& full) {
  std::string name = full;
  const size_t cut = name.find_last_of(":|.");
  if (cut != std::string::npos) name = name.substr(cut + 1);

  char side = 0;         // 'l' or 'r'
  bool as_word = false;  // side spelled Left/Right
  std::string rest = name;
  auto take_suffix = [&](const std::string& suffix, char s, bool word) {
    rest = name.substr(0, name.size() - suffix.size());
    while (!rest.empty() && is_separator(rest.back())) rest.pop_back();
    side = s;
    as_word = word;
  };
  const size_t n = name.size();
  if (n >= 3 && is_separator(name[n - 2]) && (name[n - 1] == 'L' || name[n - 1] == 'l')) {
    take_suffix(name.substr(n - 1), 'l', false);
  } else if (n >= 3 && is_separator(name[n - 2]) && (name[n - 1] == 'R' || name[n - 1] == 'r')) {
    take_suffix(name.substr(n - 1), 'r', false);
  } else if (n > 5 && (ends_with(name, "Left") || ends_with(name, "left")) &&
             (is_separator(name[n - 5]) || (name[n - 4] == 'L' && is_lower(name[n - 5])))) {
    take_suffix("Left", 'l', true);
  } else if (n > 6 && (ends_with(name, "Right") || ends_with(name, "right")) &&
             (is_separator(name[n - 6]) || (name[n - 5] == 'R' && is_lower(name[n - 6])))) {
    take_suffix("Right", 'r', true);
  } else if (n > 4 && starts_with(name, "Left") && is_upper(name[4])) {
    rest = name.substr(4), side = 'l', as_word = true;
  } else if (n > 5 && starts_with(name, "Right") && is_upper(name[5])) {
    rest = name.substr(5), side = 'r', as_word = true;
  } else if (n > 5 && (starts_with(name, "left") || starts_with(name, "Left")) &&
             is_separator(name[4])) {
    rest = name.substr(5), side = 'l', as_word = true;
  } else if (n > 6 && (starts_with(name, "right") || starts_with(name, "Right")) &&
             is_separator(name[5])) {
    rest = name.substr(6), side = 'r', as_word = true;
  } else if (n > 2 && (name[0] == 'L' || name[0] == 'l') && is_separator(name[1])) {
    rest = name.substr(2), side = 'l';
  } else if (n > 2 && (name[0] == 'R' || name[0] == 'r') && is_separator(name[1])) {
    rest = name.substr(2), side = 'r';
  }
  std::string base = lower_alnum(rest);
  if (side == 0 || base.empty()) return lower_alnum(name);
  if (as_word && (base == "jaw" || base == "mouth")) {
    return base + (side == 'l' ? "left" : "right");
  }
  return base + (side == 'l' ? "_l" : "_r");
}

int ChannelBinding::num_bound() const {
  return static_cast<int>(std::count_if(source_of_target.begin(), source_of_target.end(),
                                        [](int i) { return i >= 0; }));
}

ChannelBinding bind_channels(const std::vector<std::string>& source,
                             const std::vector<std::string>& target) {
  ChannelBinding b;
  std::unordered_map<std::string, int> by_canonical;
  for (size_t i = 0; i < source.size(); ++i) {
    const auto [it, inserted] =
        by_canonical.emplace(canonical_channel_name(source[i]), static_cast<int>(i));
    if (!inserted) b.ambiguous_source.push_back(source[i]);
  }
  std::vector<uint8_t> used(source.size(), 0);
  b.source_of_target.assign(target.size(), -1);
  for (size_t t = 0; t < target.size(); ++t) {
    const std::string c = canonical_channel_name(target[t]);
    auto it = by_canonical.find(c);
    if (it == by_canonical.end() && c.size() > 2 && (ends_with(c, "_l") || ends_with(c, "_r"))) {
      it = by_canonical.find(c.substr(0, c.size() - 2));
      if (it != by_canonical.end()) b.shared_from_unsided.push_back(target[t]);
    }
    if (it == by_canonical.end()) {
      b.unmatched_target.push_back(target[t]);
      continue;
    }
    b.source_of_target[t] = it->second;
    used[it->second] = 1;
  }
  for (size_t i = 0; i < source.size(); ++i) {
    if (!used[i]) b.unmatched_source.push_back(source[i]);
  }
  return b;
}

const std::vector<std::string>& arkit_blendshape_names() {
  static const std::vector<std::string> kNames = {"EyeBlinkLeft",
                                                  "EyeLookDownLeft",
                                                  "EyeLookInLeft",
                                                  "EyeLookOutLeft",
                                                  "EyeLookUpLeft",
                                                  "EyeSquintLeft",
                                                  "EyeWideLeft",
                                                  "EyeBlinkRight",
                                                  "EyeLookDownRight",
                                                  "EyeLookInRight",
                                                  "EyeLookOutRight",
                                                  "EyeLookUpRight",
                                                  "EyeSquintRight",
                                                  "EyeWideRight",
                                                  "JawForward",
                                                  "JawRight",
                                                  "JawLeft",
                                                  "JawOpen",
                                                  "MouthClose",
                                                  "MouthFunnel",
                                                  "MouthPucker",
                                                  "MouthRight",
                                                  "MouthLeft",
                                                  "MouthSmileLeft",
                                                  "MouthSmileRight",
                                                  "MouthFrownLeft",
                                                  "MouthFrownRight",
                                                  "MouthDimpleLeft",
                                                  "MouthDimpleRight",
                                                  "MouthStretchLeft",
                                                  "MouthStretchRight",
                                                  "MouthRollLower",
                                                  "MouthRollUpper",
                                                  "MouthShrugLower",
                                                  "MouthShrugUpper",
                                                  "MouthPressLeft",
                                                  "MouthPressRight",
                                                  "MouthLowerDownLeft",
                                                  "MouthLowerDownRight",
                                                  "MouthUpperUpLeft",
                                                  "MouthUpperUpRight",
                                                  "BrowDownLeft",
                                                  "BrowDownRight",
                                                  "BrowInnerUp",
                                                  "BrowOuterUpLeft",
                                                  "BrowOuterUpRight",
                                                  "CheekPuff",
                                                  "CheekSquintLeft",
                                                  "CheekSquintRight",
                                                  "NoseSneerLeft",
                                                  "NoseSneerRight",
                                                  "TongueOut"};
  return kNames;
}

std::string face_region(const std::string& name) {
  const std::string c = canonical_channel_name(name);
  auto starts = [&c](const char* prefix) { return c.rfind(prefix, 0) == 0; };
  if (starts("brow")) return "brows";
  if (starts("eye")) return "eyes";
  if (starts("jaw") || starts("mouthclose")) return "jaw";
  if (starts("mouth") || starts("tongue")) return "mouth";
  if (starts("cheek")) return "cheeks";
  if (starts("nose")) return "nose";
  if (starts("head")) return "head";
  return "";
}

}  // namespace retarget
