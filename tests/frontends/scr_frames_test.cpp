// SCR poses from a file paired with SLAM frames by time, as the pipeline takes them.
#include "lcl/frontends/scr_frames.hpp"

#include <gtest/gtest.h>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {
namespace {

io::Trajectory slamAt(const std::vector<double>& times) {
  io::Trajectory slam;
  for (const double t : times) slam.push_back({t, SE3(SO3(), Vector3(t, 0.0, 0.0))});
  return slam;
}

io::ScrObservation scrAt(double t, std::optional<io::ScrFitStats> fit = std::nullopt) {
  return {t, SE3(SO3(), Vector3(t, 1.0, 0.0)), fit};
}

TEST(ScrByFrame, PairsByTimeAndCarriesTheFit) {
  const io::Trajectory slam = slamAt({0.0, 0.1, 0.2, 0.3, 0.4});
  io::ScrFitStats stats;
  stats.inlier_ratio = 0.0;  // a fit that kept nothing: raised to the model's smallest
  stats.inlier_rmse = 0.8;
  stats.num_points = 4000;
  // Frame 1 has none; 0.205 pairs with frame 2 (within 0.02 s); 0.33 pairs with nothing.
  const auto by_frame = scrByFrame(slam, {scrAt(0.0), scrAt(0.205, stats), scrAt(0.33)});
  ASSERT_EQ(by_frame.size(), slam.size());
  EXPECT_TRUE(by_frame[0].has_value());
  EXPECT_FALSE(by_frame[1].has_value());
  ASSERT_TRUE(by_frame[2].has_value());
  EXPECT_FALSE(by_frame[3].has_value());
  EXPECT_FALSE(by_frame[4].has_value());
  EXPECT_DOUBLE_EQ(by_frame[2]->T_world_body.translation().x(), 0.205);
  EXPECT_FALSE(by_frame[0]->fit.has_value());
  ASSERT_TRUE(by_frame[2]->fit.has_value());
  EXPECT_DOUBLE_EQ(by_frame[2]->fit->inlier_ratio, 1e-3);
  EXPECT_DOUBLE_EQ(by_frame[2]->fit->inlier_rmse, 0.8);
  EXPECT_EQ(by_frame[2]->fit->num_points, 4000);
  EXPECT_NO_THROW(by_frame[2]->fit->validate());

  const ScrSource source = scrSourceOf(by_frame);
  EXPECT_TRUE(source(2).has_value());
  EXPECT_FALSE(source(1).has_value());
  EXPECT_FALSE(source(99).has_value());  // past the end: none, not a crash
}

TEST(ScrByFrame, NoSharedTimestampIsAnErrorNamingTheFileAndBothRanges) {
  const io::Trajectory slam = slamAt({0.0, 0.1, 0.2});
  try {
    scrByFrame(slam, {scrAt(1000.0), scrAt(1000.1)}, {}, "scr.tum");
    FAIL() << "no exception";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("scr.tum: no SCR timestamp within 0.02 s", 0), 0u) << message;
    EXPECT_NE(message.find("SCR times 1000.000000..1000.100000 s"), std::string::npos) << message;
    EXPECT_NE(message.find("SLAM times 0.000000..0.200000 s"), std::string::npos) << message;
  }
  EXPECT_TRUE(scrByFrame(slam, {}).size() == 3u);  // no SCR poses at all: SLAM only
}

}  // namespace
}  // namespace lcl::frontends
