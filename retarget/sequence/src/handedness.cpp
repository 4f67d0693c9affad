#include "sequence/handedness.h"

#include <map>

#include "sequence/channel_names.h"
#include "sequence/error.h"

namespace retarget {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The canonical name of the other side's channel, or "" when `canon` has no side.
std::string partner_of(const std::string& canon) {
  if (ends_with(canon, "_l")) return canon.substr(0, canon.size() - 2) + "_r";
  if (ends_with(canon, "_r")) return canon.substr(0, canon.size() - 2) + "_l";
  static const std::map<std::string, std::string> kWords = {
      {"jawleft", "jawright"},     {"jawright", "jawleft"}, {"mouthleft", "mouthright"},
      {"mouthright", "mouthleft"}, {"gaze0x", "gaze1x"},    {"gaze1x", "gaze0x"},
      {"gaze0y", "gaze1y"},        {"gaze1y", "gaze0y"},    {"gaze0z", "gaze1z"},
      {"gaze1z", "gaze0z"}};
  const auto found = kWords.find(canon);
  return found == kWords.end() ? "" : found->second;
}

// Whether a mirror changes the sign of the channel (its canonical name without the side).
bool flips_sign(const std::string& canon) {
  std::string base = canon;
  if (ends_with(base, "_l") || ends_with(base, "_r")) base.resize(base.size() - 2);
  static const char* const kFlipped[] = {"headyaw", "headroll", "eyeyaw",     "eyeroll", "posetx",
                                         "posery",  "poserz",   "gazeanglex", "gaze0x",  "gaze1x"};
  for (const char* name : kFlipped) {
    if (base == name) return true;
  }
  return false;
}

void trade(Sequence& s, int a, int b) { s.values.col(a).swap(s.values.col(b)); }

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The column of `name`: the exact name, else the one channel of the same canonical form.
int column_of(const Sequence& s, const std::string& name) {
  const int exact = s.channel_index(name);
  if (exact >= 0) return exact;
  const std::string canon = canonical_channel_name(name);
  for (int j = 0; j < s.num_channels(); ++j) {
    if (canonical_channel_name(s.channels[static_cast<size_t>(j)]) == canon) return j;
  }
  return -1;
}

}  // namespace

ChannelSwap parse_channel_swap(const std::string& text, const std::string& where) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos || comma == 0 || comma + 1 == text.size() ||
      text.find(',', comma + 1) != std::string::npos) {
    throw InputError(where, 0, 0,
                     "swap \"" + text +
                         "\": expected two channel names, A,B (e.g. "
                         "MouthLeft,MouthRight)");
  }
  ChannelSwap swap{text.substr(0, comma), text.substr(comma + 1)};
  if (swap.first == swap.second) {
    throw InputError(where, 0, 0, "swap \"" + text + "\": a channel cannot trade with itself");
  }
  return swap;
}

void apply_handedness(Sequence& s, bool mirror, const std::vector<ChannelSwap>& swaps,
                      const std::string& file) {
  const int channels = s.num_channels();
  if (mirror) {
    std::vector<std::string> canon(static_cast<size_t>(channels));
    std::map<std::string, int> column;
    for (int j = 0; j < channels; ++j) {
      canon[static_cast<size_t>(j)] = canonical_channel_name(s.channels[static_cast<size_t>(j)]);
      column.emplace(canon[static_cast<size_t>(j)], j);  // the first of a repeated form
    }
    int pairs = 0;
    std::vector<std::string> alone, negated;
    for (int j = 0; j < channels; ++j) {
      const std::string partner = partner_of(canon[static_cast<size_t>(j)]);
      if (partner.empty()) continue;
      const auto other = column.find(partner);
      if (other == column.end()) {
        alone.push_back(s.channels[static_cast<size_t>(j)]);
      } else if (other->second > j) {
        trade(s, j, other->second);
        ++pairs;
      }
    }
    for (int j = 0; j < channels; ++j) {
      if (!flips_sign(canon[static_cast<size_t>(j)])) continue;
      s.values.col(j) = -s.values.col(j);
      negated.push_back(s.channels[static_cast<size_t>(j)]);
    }
    std::string note =
        "mirror: traded " + std::to_string(pairs) + " left/right pair" + (pairs == 1 ? "" : "s");
    if (!negated.empty()) note += "; negated " + joined(negated);
    if (!alone.empty()) note += "; no other side for " + joined(alone);
    s.notes.push_back(note);
  }
  for (const ChannelSwap& swap : swaps) {
    const int a = column_of(s, swap.first), b = column_of(s, swap.second);
    for (const auto& [name, at] : {std::pair{swap.first, a}, std::pair{swap.second, b}}) {
      if (at < 0) {
        throw InputError(file, 0, 0,
                         "swap " + swap.first + "," + swap.second + ": no channel " + name +
                             " in this source (its channels: " + joined(s.channels) + ")");
      }
    }
    if (a == b) {
      throw InputError(file, 0, 0,
                       "swap " + swap.first + "," + swap.second + ": both name the same channel " +
                           s.channels[static_cast<size_t>(a)]);
    }
    trade(s, a, b);
    s.notes.push_back("swap: " + s.channels[static_cast<size_t>(a)] + " <-> " +
                      s.channels[static_cast<size_t>(b)]);
  }
}

}  // namespace retarget
