#include "detect/grid/grid_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace lookout::grid {
namespace {

int CountColour(const cv::Mat& img, const cv::Vec3b& colour) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) n += img.at<cv::Vec3b>(r, c) == colour;
  return n;
}

// The rows and columns that hold `colour`: its pixels' bounding box (rows / cols at
// rmin > rmax when there are none).
struct ColourExtent {
  int rmin, rmax, cmin, cmax;
};
ColourExtent ExtentOf(const cv::Mat& img, const cv::Vec3b& colour) {
  ColourExtent e{img.rows, -1, img.cols, -1};
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      if (img.at<cv::Vec3b>(r, c) == colour)
        e = {std::min(e.rmin, r), std::max(e.rmax, r), std::min(e.cmin, c), std::max(e.cmax, c)};
  return e;
}

// A 10 m grid about the origin, 5 cm cells, nothing inserted (all unknown).
OccupancyGridOptions EmptyGridOptions() {
  OccupancyGridOptions g;
  g.width_m = g.height_m = 10;
  g.origin_x_m = g.origin_y_m = -5;
  g.resolution_m = 0.05;
  return g;
}

// The self filter's boxes are drawn where they lie at the laser's pose: a box 1 m ahead of
// a laser turned 90 degrees left is 1 m "up" (global +y) in the image, in cyan; without
// outlines there is no cyan at all.
TEST(GridRendererTest, DrawsTheSelfBoxesAtTheLaserPose) {
  const OccupancyGrid grid(EmptyGridOptions());
  const Pose2D laser{0, 0, std::numbers::pi / 2};
  GridRenderOptions o;
  o.width_m = o.height_m = 4;
  o.metres_per_pixel = 0.02;  // 200 x 200, the laser in the middle
  const cv::Vec3b cyan(255, 255, 0);
  EXPECT_EQ(CountColour(RenderGrid(grid, MovingDetection{}, laser, o), cyan), 0);
  o.outlines = LaserBoxOutlines({{0.9, -0.1, 1.1, 0.1}}, laser);
  ASSERT_EQ(o.outlines.size(), 1u);
  EXPECT_NEAR(o.outlines[0][0].x(), 0.1, 1e-12);  // (0.9, -0.1) turned left: (0.1, 0.9)
  EXPECT_NEAR(o.outlines[0][0].y(), 0.9, 1e-12);
  const cv::Mat img = RenderGrid(grid, MovingDetection{}, laser, o);
  EXPECT_GT(CountColour(img, cyan), 30);  // four sides of 10 px
  const ColourExtent e = ExtentOf(img, cyan);
  // Global y 0.9..1.1 is rows 45..55 (row 0 at y = 2), x -0.1..0.1 columns 95..105.
  EXPECT_NEAR(e.rmin, 45, 1);
  EXPECT_NEAR(e.rmax, 55, 1);
  EXPECT_NEAR(e.cmin, 95, 1);
  EXPECT_NEAR(e.cmax, 105, 1);
}

// With a person threshold, an object whose person score reaches it is drawn in magenta and
// the others (below it, or unscored) in green; without one every object is green.
TEST(GridRendererTest, PersonLikeObjectsAreDrawnApart) {
  const OccupancyGrid grid(EmptyGridOptions());
  MovingDetection det;
  const auto object = [](double x, float score) {
    MovingObject o;
    o.centroid = {x, 1.0};
    o.min = {x - 0.1, 0.9};
    o.max = {x + 0.1, 1.1};
    o.person_score = score;
    return o;
  };
  det.objects = {object(-1.0, 0.8f), object(0.0, -0.5f), object(1.0, std::numeric_limits<float>::quiet_NaN())};
  GridRenderOptions o;
  o.width_m = o.height_m = 4;
  o.metres_per_pixel = 0.02;
  const cv::Vec3b magenta(255, 0, 255), green(0, 170, 0);
  const Pose2D robot{0, -1.5, 0};
  const cv::Mat plain = RenderGrid(grid, det, robot, o);
  EXPECT_EQ(CountColour(plain, magenta), 0);
  const ColourExtent all = ExtentOf(plain, green);  // x -1.2 .. 1.2 (0.1 m pads): all three green
  EXPECT_NEAR(all.cmin, 40, 2);
  EXPECT_NEAR(all.cmax, 160, 2);
  o.person_min_score = 0.0f;
  const cv::Mat scored = RenderGrid(grid, det, robot, o);
  EXPECT_GT(CountColour(scored, magenta), 60);  // a 20 px box, 2 px thick
  const ColourExtent person = ExtentOf(scored, magenta);  // the left box, x -1.2 .. -0.8
  EXPECT_NEAR(person.cmin, 40, 2);  // a 2 px line reaches a pixel further out
  EXPECT_NEAR(person.cmax, 60, 2);
  const ColourExtent rest = ExtentOf(scored, green);  // the other two stay green
  EXPECT_NEAR(rest.cmin, 90, 2);
  EXPECT_NEAR(rest.cmax, 160, 2);
}

}  // namespace
}  // namespace lookout::grid
