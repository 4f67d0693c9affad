#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "retarget_sequence_test_util.h"
#include "sequence/channel_names.h"

using retarget::bind_channels;
using retarget::canonical_channel_name;

TEST(ChannelNames, ConventionsMeetInOneCanonicalForm) {
  EXPECT_EQ(canonical_channel_name("EyeBlinkLeft"), "eyeblink_l");
  EXPECT_EQ(canonical_channel_name("eyeBlinkLeft"), "eyeblink_l");
  EXPECT_EQ(canonical_channel_name("eyeBlink_L"), "eyeblink_l");
  EXPECT_EQ(canonical_channel_name("eyeBlink_l"), "eyeblink_l");
  EXPECT_EQ(canonical_channel_name("eye_blink_left"), "eyeblink_l");
  EXPECT_EQ(canonical_channel_name("MouthSmileRight"), "mouthsmile_r");
  EXPECT_EQ(canonical_channel_name("mouthSmile_R"), "mouthsmile_r");
  EXPECT_EQ(canonical_channel_name("JawOpen"), "jawopen");
  EXPECT_EQ(canonical_channel_name("LeftEyeYaw"), "eyeyaw_l");
  EXPECT_EQ(canonical_channel_name("HeadYaw"), "headyaw");
  EXPECT_EQ(canonical_channel_name("blendShape1.eyeBlink_L"), "eyeblink_l");
  EXPECT_EQ(canonical_channel_name("ns:face|jawOpen"), "jawopen");
  // Words that merely end in "left" are not sides.
  EXPECT_EQ(canonical_channel_name("cleft"), "cleft");
}

TEST(ChannelNames, DirectionalShapesAreNotSides) {
  EXPECT_EQ(canonical_channel_name("JawLeft"), "jawleft");
  EXPECT_EQ(canonical_channel_name("jawLeft"), "jawleft");
  EXPECT_EQ(canonical_channel_name("JawRight"), "jawright");
  EXPECT_EQ(canonical_channel_name("MouthLeft"), "mouthleft");
  EXPECT_EQ(canonical_channel_name("mouthRight"), "mouthright");
  EXPECT_EQ(canonical_channel_name("jaw_L"), "jaw_l");  // a sided jaw shape is something else
  const auto b =
      bind_channels({"JawLeft", "MouthRight"}, {"jaw_L", "jawLeft", "mouthRight", "mouth_R"});
  EXPECT_EQ(b.source_of_target, (std::vector<int>{-1, 0, 1, -1}));
  EXPECT_EQ(b.unmatched_target, (std::vector<std::string>{"jaw_L", "mouth_R"}));
}

TEST(ChannelNames, UnsidedSourceDrivesBothSides) {
  const auto b = bind_channels(
      {"CheekPuff", "BrowInnerUp", "TongueOut", "Mystery"},
      {"cheekPuff_L", "cheekPuff_R", "browInnerUp_L", "browInnerUp_R", "cheekRaiser_L"});
  EXPECT_EQ(b.source_of_target, (std::vector<int>{0, 0, 1, 1, -1}));
  EXPECT_EQ(b.shared_from_unsided.size(), 4u);
  EXPECT_EQ(b.unmatched_source, (std::vector<std::string>{"TongueOut", "Mystery"}));
  EXPECT_EQ(b.unmatched_target, (std::vector<std::string>{"cheekRaiser_L"}));
  EXPECT_EQ(b.num_bound(), 4);
}

TEST(ChannelNames, AmbiguousSourcesAreReported) {
  const auto b = bind_channels({"eyeBlinkLeft", "EyeBlinkLeft"}, {"eyeBlink_L"});
  EXPECT_EQ(b.source_of_target, (std::vector<int>{0}));
  EXPECT_EQ(b.ambiguous_source, (std::vector<std::string>{"EyeBlinkLeft"}));
}

// The real names: ICT-FaceKit's expression OBJs and a Live Link Face header.
TEST(ChannelNames, LiveLinkFaceBindsEveryIctShapeWithAnArkitCounterpart) {
  const std::string ict = shared_data("ict-facekit");
  const std::string take = shared_data("livelinkface/S07-001.csv");
  if (!std::filesystem::exists(ict) || !std::filesystem::exists(take)) {
    GTEST_SKIP() << "would use " << ict << "/*.obj and " << take;
  }
  std::vector<std::string> ict_shapes;
  for (const auto& e : std::filesystem::directory_iterator(ict)) {
    if (e.path().extension() != ".obj") continue;
    const std::string stem = e.path().stem().string();
    if (stem == "generic_neutral_mesh" || stem.rfind("identity", 0) == 0) continue;
    ict_shapes.push_back(stem);
  }
  std::sort(ict_shapes.begin(), ict_shapes.end());
  ASSERT_EQ(ict_shapes.size(), 57u);
  std::ifstream in(take);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> source;
  size_t start = 0;
  while (start <= header.size()) {
    size_t end = header.find(',', start);
    if (end == std::string::npos) end = header.size();
    std::string cell = header.substr(start, end - start);
    if (!cell.empty() && cell.back() == '\r') cell.pop_back();
    source.push_back(cell);
    start = end + 1;
  }
  source.erase(source.begin(), source.begin() + 2);  // Timecode, BlendShapeCount
  ASSERT_EQ(source.size(), 61u);

  const auto b = bind_channels(source, ict_shapes);
  // ICT shapes without an ARKit counterpart: cheekRaiser and PupilDilate, both sides.
  std::vector<std::string> unmatched = b.unmatched_target;
  std::sort(unmatched.begin(), unmatched.end());
  EXPECT_EQ(unmatched, (std::vector<std::string>{"PupilDilate_L", "PupilDilate_R", "cheekRaiser_L",
                                                 "cheekRaiser_R"}));
  EXPECT_EQ(b.num_bound(), 53);
  // ARKit shapes left over: only TongueOut; the 9 head/eye angles drive no blendshape.
  std::vector<std::string> left_over;
  for (const std::string& s : b.unmatched_source) {
    if (std::find(retarget::arkit_blendshape_names().begin(),
                  retarget::arkit_blendshape_names().end(),
                  s) != retarget::arkit_blendshape_names().end())
      left_over.push_back(s);
  }
  EXPECT_EQ(left_over, (std::vector<std::string>{"TongueOut"}));
  EXPECT_EQ(b.unmatched_source.size(), 1u + 9u);
  EXPECT_TRUE(b.ambiguous_source.empty());
  // Spot checks of well-known pairs.
  auto driver = [&](const std::string& target) {
    const auto it = std::find(ict_shapes.begin(), ict_shapes.end(), target);
    EXPECT_NE(it, ict_shapes.end()) << target;
    const int s = b.source_of_target[it - ict_shapes.begin()];
    return s < 0 ? std::string("-") : source[s];
  };
  EXPECT_EQ(driver("eyeBlink_L"), "EyeBlinkLeft");
  EXPECT_EQ(driver("jawLeft"), "JawLeft");
  EXPECT_EQ(driver("jawRight"), "JawRight");
  EXPECT_EQ(driver("mouthLeft"), "MouthLeft");
  EXPECT_EQ(driver("mouthRight"), "MouthRight");
  EXPECT_EQ(driver("cheekPuff_L"), "CheekPuff");
  EXPECT_EQ(driver("cheekPuff_R"), "CheekPuff");
  EXPECT_EQ(driver("browInnerUp_R"), "BrowInnerUp");
  EXPECT_EQ(driver("mouthSmile_R"), "MouthSmileRight");
  EXPECT_EQ(driver("eyeLookOut_L"), "EyeLookOutLeft");
}

TEST(ChannelNames, FaceRegionsFromTheCanonicalName) {
  EXPECT_EQ(retarget::face_region("BrowInnerUp"), "brows");
  EXPECT_EQ(retarget::face_region("browDown_L"), "brows");
  EXPECT_EQ(retarget::face_region("EyeBlinkLeft"), "eyes");
  EXPECT_EQ(retarget::face_region("LeftEyeYaw"), "eyes");
  EXPECT_EQ(retarget::face_region("JawOpen"), "jaw");
  EXPECT_EQ(retarget::face_region("MouthClose"), "jaw");
  EXPECT_EQ(retarget::face_region("blendShape1.mouthSmile_L"), "mouth");
  EXPECT_EQ(retarget::face_region("TongueOut"), "mouth");
  EXPECT_EQ(retarget::face_region("CheekSquintRight"), "cheeks");
  EXPECT_EQ(retarget::face_region("NoseSneerLeft"), "nose");
  EXPECT_EQ(retarget::face_region("HeadYaw"), "head");
  EXPECT_EQ(retarget::face_region("Timecode"), "");
  // Every ARKit shape has a face region.
  for (const std::string& n : retarget::arkit_blendshape_names()) {
    EXPECT_NE(retarget::face_region(n), "") << n;
  }
}
