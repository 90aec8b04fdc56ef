// manifest.json (shot/manifest.h): each frame's state hash and look survive a round trip; a
// look is 16 hex digits or absent (an older list: it matches no run's); FrameLook changes with
// every option it covers.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "shot/manifest.h"

namespace guidesim {
namespace {

Manifest Sample() {
  Manifest m;
  m.version = "0.1.0";
  m.scene_hash = "0123456789abcdef";
  m.fps = 30;
  m.width = 96;
  m.height = 64;
  m.samples = 2;
  m.frame_count = 3;
  m.overlays = "paths,trails";
  m.frames["frame_00000.png"] = {"00000000000000aa", FrameLook(96, 64, 2, "paths,trails")};
  m.frames["frame_00002.png"] = {"00000000000000bb", FrameLook(96, 64, 2, "")};
  return m;
}

TEST(Manifest, FramesKeepTheirStateAndLookThroughJson) {
  const Manifest m = Sample();
  Manifest back;
  ASSERT_TRUE(Manifest::FromJson(m.ToJson(), &back).ok());
  EXPECT_TRUE(back.SameShot(m));
  EXPECT_EQ(back.overlays, "paths,trails");
  EXPECT_EQ(back.frames, m.frames);
}

TEST(Manifest, ALookIsSixteenHexDigitsOrAbsent) {
  std::string text = Sample().ToJson();
  // An older list, without looks: read, with an empty look that no run has.
  std::string old = text;
  for (size_t at; (at = old.find(",\n   \"look\"")) != std::string::npos;) {
    old.erase(at, old.find('\n', at + 2) - at);
  }
  Manifest back;
  ASSERT_TRUE(Manifest::FromJson(old, &back).ok()) << old;
  EXPECT_EQ(back.frames.at("frame_00000.png").look, "");
  EXPECT_EQ(back.frames.at("frame_00000.png").state_hash, "00000000000000aa");
  // A look that is not 16 hex digits: the list is not taken.
  const size_t at = text.find("\"look\": \"fnv1a64:") + 17;
  text.replace(at, 16, "../../etc/passwd");
  const Status s = Manifest::FromJson(text, &back);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "the look of frame_00000.png is not 16 hex digits");
}

TEST(Manifest, EveryOptionOfTheLookChangesIt) {
  const std::set<std::string> looks = {
      FrameLook(96, 64, 2, ""),       FrameLook(97, 64, 2, ""),  FrameLook(96, 65, 2, ""),
      FrameLook(96, 64, 4, ""),       FrameLook(96, 64, 2, "paths"),
      FrameLook(96, 64, 2, "trails"), FrameLook(96, 64, 2, "paths,trails")};
  EXPECT_EQ(looks.size(), 7u);
  EXPECT_EQ(FrameLook(96, 64, 2, "paths"), FrameLook(96, 64, 2, "paths"));
}

}  // namespace
}  // namespace guidesim
