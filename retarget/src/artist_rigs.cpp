#include "retarget/artist_rigs.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "retarget/evaluation.h"
#include "sequence/channel_names.h"

namespace retarget {
namespace {

double uniform(SplitMix64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng.next() >> 11) * 0x1.0p-53;
}

// The face regions, as canonical base names; a trailing '*' stands for the _l and _r curves.
const std::vector<std::vector<std::string>>& regions() {
  static const std::vector<std::vector<std::string>> r = {
      {"browdown*", "browinnerup", "browouterup*"},
      {"eyeblink*", "eyesquint*", "eyewide*", "eyelookup*", "eyelookdown*", "eyelookin*",
       "eyelookout*"},
      {"jawopen", "jawforward", "jawleft", "jawright", "mouthclose"},
      {"mouthsmile*", "mouthfrown*", "mouthpucker", "mouthfunnel", "mouthstretch*", "mouthdimple*",
       "mouthrolllower", "mouthrollupper", "mouthshruglower", "mouthshrugupper", "mouthpress*",
       "mouthlowerdown*", "mouthupperup*", "mouthleft", "mouthright"},
      {"cheekpuff", "cheeksquint*", "nosesneer*"},
  };
  return r;
}
const char* const kRegionNames[] = {"brows", "eyes", "jaw", "mouth", "cheeks"};

// Two-sided sliders: positive curves, negative curves ('*' = both sides).
struct SliderSpec {
  const char* name;
  const char* region;
  std::vector<std::string> pos, neg;
};
const std::vector<SliderSpec>& sliders() {
  static const std::vector<SliderSpec> s = {
      {"smile_frown", "mouth", {"mouthsmile*"}, {"mouthfrown*"}},
      {"brow_up_down", "brows", {"browouterup*", "browinnerup"}, {"browdown*"}},
      {"eyes_x", "eyes", {"eyelookout_l", "eyelookin_r"}, {"eyelookin_l", "eyelookout_r"}},
      {"eyes_y", "eyes", {"eyelookup*"}, {"eyelookdown*"}},
      {"jaw_x", "jaw", {"jawleft"}, {"jawright"}},
      {"mouth_x", "mouth", {"mouthleft"}, {"mouthright"}},
      {"lids_open_close", "eyes", {"eyewide*"}, {"eyeblink*"}},
  };
  return s;
}
// Sided bases for L/R pairs.
const char* const kSided[] = {"eyeblink",     "eyesquint",   "mouthsmile",  "mouthfrown",
                              "browdown",     "browouterup", "cheeksquint", "nosesneer",
                              "mouthstretch", "mouthupperup"};

// The region of a sided base, by the region table.
std::string sided_region(const std::string& base) {
  for (size_t r = 0; r < regions().size(); ++r) {
    for (const std::string& pattern : regions()[r]) {
      if (pattern == base + "*") return kRegionNames[r];
    }
  }
  return "mixed";
}

struct Lookup {
  std::map<std::string, int> column;  // canonical name -> source column
  // '*' expands to both sides; names the source lacks are dropped.
  std::vector<int> find(const std::string& pattern) const {
    std::vector<int> out;
    auto add = [&](const std::string& n) {
      auto it = column.find(n);
      if (it != column.end()) out.push_back(it->second);
    };
    if (!pattern.empty() && pattern.back() == '*') {
      const std::string base = pattern.substr(0, pattern.size() - 1);
      add(base + "_l");
      add(base + "_r");
    } else {
      add(pattern);
    }
    return out;
  }
  std::vector<int> find_all(const std::vector<std::string>& patterns) const {
    std::vector<int> out;
    for (const auto& p : patterns) {
      for (int c : find(p)) out.push_back(c);
    }
    return out;
  }
};

void random_response(SplitMix64& rng, ArtistTerm& t) {
  t.response = static_cast<int>(rng.below(4));
  t.shape = t.response == 1   ? uniform(rng, 2.0, 5.0)
            : t.response == 3 ? uniform(rng, 0.5, 2.0)
                              : 1.0;
  t.gain = uniform(rng, 0.6, 1.2);
}

double respond(const ArtistTerm& t, double u) {
  double v = 0.0;
  switch (t.response) {
    case 0:
      v = std::clamp(u, 0.0, 1.0);
      break;
    case 1: {
      const double c = std::clamp(u, 0.0, 1.5);
      v = (1.0 - std::exp(-t.shape * c)) / (1.0 - std::exp(-t.shape));
      break;
    }
    case 2: {
      const double c = std::clamp(u, 0.0, 1.0);
      v = c * c * (3.0 - 2.0 * c);
      break;
    }
    default:
      v = std::pow(std::clamp(u, 0.0, 1.0), t.shape);
  }
  return t.gain * v;
}

// A sparse weighted term over `pool`: the first curve weight ~1, up to two more ~0.2-0.6.
ArtistTerm sparse_term(SplitMix64& rng, std::vector<int> pool) {
  ArtistTerm t;
  const int count =
      std::min<int>(static_cast<int>(pool.size()), 1 + static_cast<int>(rng.below(3)));
  for (int i = 0; i < count; ++i) {
    const size_t j = static_cast<size_t>(rng.below(pool.size()));
    t.inputs.push_back(pool[j]);
    t.weights.push_back(i == 0 ? uniform(rng, 0.8, 1.3) : uniform(rng, 0.2, 0.6));
    pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(j));
  }
  random_response(rng, t);
  return t;
}

}  // namespace

std::vector<int> ArtistRig::brow_controls() const {
  std::vector<int> brows;
  for (size_t j = 0; j < controls.size(); ++j) {
    if (controls[j].region == "brows") brows.push_back(static_cast<int>(j));
  }
  return brows;
}

void ArtistRig::ranges(std::vector<double>& min, std::vector<double>& max) const {
  min.clear();
  max.clear();
  for (const ArtistControl& c : controls) {
    if (c.terms.empty()) {
      min.push_back(0.0);
      max.push_back(1.0);
      continue;
    }
    double lo = c.constant, hi = c.constant;
    for (size_t k = 0; k < c.terms.size(); ++k) {
      const ArtistTerm& t = c.terms[k];
      // The response's greatest value: at u = 1.5 for the saturating one (it clamps there), 1
      // for the others.
      const double top = respond(t, t.response == 1 ? 1.5 : 1.0);
      (k == 0 ? hi : lo) += (k == 0 ? 1.0 : -1.0) * top;
    }
    min.push_back(lo);
    max.push_back(hi);
  }
}

std::vector<std::string> ArtistRig::names() const {
  std::vector<std::string> n;
  for (const auto& c : controls) n.push_back(c.name);
  return n;
}

Eigen::MatrixXd ArtistRig::evaluate(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd T(X.rows(), static_cast<long>(controls.size()));
  for (size_t j = 0; j < controls.size(); ++j) {
    const ArtistControl& c = controls[j];
    for (long i = 0; i < X.rows(); ++i) {
      double v = c.constant;
      for (size_t k = 0; k < c.terms.size(); ++k) {
        const ArtistTerm& t = c.terms[k];
        double u = 0.0;
        if (t.product) {
          u = t.weights[0] * X(i, t.inputs[0]) * X(i, t.inputs[1]);
        } else {
          for (size_t q = 0; q < t.inputs.size(); ++q) u += t.weights[q] * X(i, t.inputs[q]);
        }
        v += (k == 0 ? 1.0 : -1.0) * respond(t, u);
      }
      T(i, static_cast<long>(j)) = v;
    }
  }
  return T;
}

std::string ArtistRig::describe(const std::vector<std::string>& source_channels) const {
  static const char* const kResp[] = {"linear", "saturating", "smoothstep", "power"};
  std::ostringstream o;
  for (const auto& c : controls) {
    o << c.name << " (" << c.kind << ")";
    for (size_t k = 0; k < c.terms.size(); ++k) {
      const ArtistTerm& t = c.terms[k];
      o << (k == 0 ? " = " : " - ") << kResp[t.response] << "(";
      for (size_t q = 0; q < t.inputs.size(); ++q) {
        if (t.product) {
          o << (q ? " * " : "") << source_channels[static_cast<size_t>(t.inputs[q])];
        } else {
          o << (q ? " + " : "") << t.weights[q] << " "
            << source_channels[static_cast<size_t>(t.inputs[q])];
        }
      }
      o << ")";
    }
    if (c.terms.empty()) o << " = " << c.constant;
    o << "\n";
  }
  return o.str();
}

ArtistRig generate_artist_rig(const std::vector<std::string>& source_channels, uint64_t seed) {
  Lookup look;
  for (size_t i = 0; i < source_channels.size(); ++i) {
    look.column.emplace(canonical_channel_name(source_channels[i]), static_cast<int>(i));
  }
  SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
  ArtistRig rig;
  rig.seed = seed;
  const int n = 8 + static_cast<int>(rng.below(9));
  // The kinds: each special one once, then random ones up to n controls.
  std::vector<std::string> kinds = {"slider", "combo", "sided", "dead", "constant"};
  int count = 6;  // sided makes two
  while (count < n) {
    const uint64_t r = rng.below(20);
    std::string k = r < 10 ? "region" : r < 14 ? "slider" : r < 17 ? "combo" : "sided";
    if (k == "sided" && count + 2 > n) k = "region";
    kinds.push_back(k);
    count += k == "sided" ? 2 : 1;
  }
  int serial = 0;
  auto name_of = [&](const std::string& base) { return base + "_" + std::to_string(serial++); };
  for (const std::string& kind : kinds) {
    if (kind == "dead" || kind == "constant") {
      ArtistControl c;
      c.kind = kind;
      c.region = "none";
      c.name = name_of(kind);
      c.constant = kind == "dead" ? 0.0 : std::round(uniform(rng, 0.1, 0.9) * 100) / 100;
      rig.controls.push_back(c);
    } else if (kind == "region") {
      const size_t r = static_cast<size_t>(rng.below(regions().size()));
      const std::vector<int> pool = look.find_all(regions()[r]);
      if (pool.empty()) continue;
      ArtistControl c;
      c.kind = kind;
      c.region = kRegionNames[r];
      c.name = name_of(kRegionNames[r]);
      c.terms.push_back(sparse_term(rng, pool));
      rig.controls.push_back(c);
    } else if (kind == "slider") {
      const SliderSpec& s = sliders()[static_cast<size_t>(rng.below(sliders().size()))];
      const std::vector<int> pos = look.find_all(s.pos), neg = look.find_all(s.neg);
      if (pos.empty() || neg.empty()) continue;
      ArtistControl c;
      c.kind = kind;
      c.region = s.region;
      c.name = name_of(s.name);
      for (const auto* side : {&pos, &neg}) {
        ArtistTerm t;
        const double w = uniform(rng, 0.8, 1.4) / static_cast<double>(side->size());
        for (int col : *side) {
          t.inputs.push_back(col);
          t.weights.push_back(w * uniform(rng, 0.8, 1.2));
        }
        random_response(rng, t);
        c.terms.push_back(t);
      }
      rig.controls.push_back(c);
    } else if (kind == "combo") {
      // The jaw with a mouth shape, or two curves of different regions.
      std::vector<int> a = look.find_all(regions()[2]);
      std::vector<int> b = look.find_all(regions()[3]);
      if (rng.below(2) == 1) {
        const size_t r1 = static_cast<size_t>(rng.below(regions().size()));
        const size_t r2 =
            (r1 + 1 + static_cast<size_t>(rng.below(regions().size() - 1))) % regions().size();
        a = look.find_all(regions()[r1]);
        b = look.find_all(regions()[r2]);
      }
      if (a.empty() || b.empty()) continue;
      ArtistControl c;
      c.kind = kind;
      c.region = "mixed";
      c.name = name_of("combo");
      ArtistTerm t;
      t.product = true;
      t.inputs = {a[static_cast<size_t>(rng.below(a.size()))],
                  b[static_cast<size_t>(rng.below(b.size()))]};
      t.weights = {uniform(rng, 2.0, 4.0)};
      random_response(rng, t);
      c.terms.push_back(t);
      rig.controls.push_back(c);
    } else {  // sided
      const std::string base = kSided[rng.below(sizeof(kSided) / sizeof(kSided[0]))];
      const std::vector<int> l = look.find(base + "_l"), r = look.find(base + "_r");
      if (l.empty() || r.empty()) continue;
      const double asym = uniform(rng, -0.4, 0.4);
      const ArtistTerm shared = sparse_term(rng, {l[0]});
      // An optional second curve of the same region on each side.
      for (int side = 0; side < 2; ++side) {
        ArtistControl c;
        c.kind = kind;
        c.region = sided_region(base);
        c.name = name_of(base + (side == 0 ? "_L" : "_R"));
        ArtistTerm t = shared;
        t.inputs = {side == 0 ? l[0] : r[0]};
        t.weights = {shared.weights[0] * (side == 0 ? 1.0 + asym : 1.0 - asym)};
        c.terms.push_back(t);
        rig.controls.push_back(c);
      }
    }
  }
  // Column order shuffled (Fisher-Yates), as a rig lists its controls in no particular order.
  for (size_t i = rig.controls.size(); i > 1; --i) {
    std::swap(rig.controls[i - 1], rig.controls[static_cast<size_t>(rng.below(i))]);
  }
  return rig;
}

}  // namespace retarget
