#include <ahqp/render/snapshot_renderer.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace ahqp::render {
namespace {

const std::filesystem::path kScene = std::filesystem::path(AHQP_TEST_DATA_DIR) / "two_boxes.xml";

SnapshotSettings small_view() {
  SnapshotSettings s;
  s.width = 320;
  s.height = 240;
  s.camera.lookat = {0.0, 0.0, 0.1};
  s.camera.distance = 2.0;
  s.camera.elevation = -30.0;
  return s;
}

Eigen::VectorXd boxes_at(double y_red, double y_blue) {
  Eigen::VectorXd qpos(14);
  qpos << 0, y_red, 0.1, 1, 0, 0, 0, 0, y_blue, 0.1, 1, 0, 0, 0;
  return qpos;
}

// Mean column of the pixels whose colour is dominated by channel `c`; -1 when there are none.
double mean_column(const std::vector<unsigned char>& rgb, int width, int c, int* count) {
  double sum = 0.0;
  *count = 0;
  for (std::size_t p = 0; p < rgb.size() / 3; ++p) {
    const int v = rgb[3 * p + c];
    const int others = rgb[3 * p + (c + 1) % 3] + rgb[3 * p + (c + 2) % 3];
    if (v > 80 && v > 2 * others) {
      sum += static_cast<double>(p % static_cast<std::size_t>(width));
      ++*count;
    }
  }
  return *count ? sum / *count : -1.0;
}

TEST(SnapshotRenderer, TheImageFollowsQpos) {
  SnapshotRenderer renderer(kScene, small_view());
  ASSERT_EQ(renderer.num_positions(), 14);
  int red = 0, blue = 0;
  const auto before = renderer.render(boxes_at(-0.3, 0.3));
  ASSERT_EQ(before.size(), 320u * 240u * 3u);
  const double red_before = mean_column(before, 320, 0, &red);
  const double blue_before = mean_column(before, 320, 2, &blue);
  ASSERT_GT(red, 100);
  ASSERT_GT(blue, 100);
  const auto after = renderer.render(boxes_at(0.3, -0.3));  // the boxes swap places
  const double red_after = mean_column(after, 320, 0, &red);
  const double blue_after = mean_column(after, 320, 2, &blue);
  ASSERT_GT(red, 100);
  ASSERT_GT(blue, 100);
  EXPECT_NEAR(red_after, blue_before, 3.0);
  EXPECT_NEAR(blue_after, red_before, 3.0);
  EXPECT_GT(std::abs(red_before - blue_before), 40.0);
}

TEST(SnapshotRenderer, MarkersAreDrawn) {
  SnapshotRenderer renderer(kScene, small_view());
  int green = 0;
  mean_column(renderer.render(boxes_at(-0.3, 0.3)), 320, 1, &green);
  EXPECT_EQ(green, 0);
  Marker marker;
  marker.position = {0.0, 0.0, 0.3};
  marker.radius = 0.05;
  marker.rgba = {0.0f, 1.0f, 0.0f, 1.0f};
  mean_column(renderer.render(boxes_at(-0.3, 0.3), {marker}), 320, 1, &green);
  EXPECT_GT(green, 50);
}

TEST(SnapshotRenderer, WritesAPng) {
  SnapshotRenderer renderer(kScene, small_view());
  const auto png = std::filesystem::temp_directory_path() / "ahqp_test_snapshot.png";
  renderer.render_png(boxes_at(-0.3, 0.3), png);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  std::filesystem::remove(png);
  EXPECT_THROW(renderer.render_png(boxes_at(-0.3, 0.3), "/nonexistent-dir/x.png"), RenderError);
}

TEST(SnapshotRenderer, BadInputIsAnError) {
  EXPECT_THROW(SnapshotRenderer("/nonexistent/scene.xml"), RenderError);
  SnapshotRenderer renderer(kScene, small_view());
  EXPECT_THROW(renderer.render(Eigen::VectorXd::Zero(3)), RenderError);
  SnapshotSettings tiny = small_view();
  tiny.width = 2;
  EXPECT_THROW(SnapshotRenderer(kScene, tiny), RenderError);
}

}  // namespace
}  // namespace ahqp::render
