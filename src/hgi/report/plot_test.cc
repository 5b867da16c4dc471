#include "hgi/report/plot.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "hgi/report/axis_ticks.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::report {
namespace {

TEST(NiceTicks, UsesSteppingOfOneTwoOrFive) {
  const AxisTicks t = NiceTicks(0, 1, 5);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_DOUBLE_EQ(t.values.back(), 1.0);
  EXPECT_EQ(t.decimals, 1);
  const AxisTicks big = NiceTicks(-130, 470, 6);
  EXPECT_DOUBLE_EQ(big.step, 100);
  EXPECT_DOUBLE_EQ(big.values.front(), -100);
  EXPECT_EQ(FormatTick(0.4, 1, 0.2), "0.4");
  EXPECT_EQ(FormatTick(-100, 0, 100), "-100");
}

// Counts pixels close to a colour (anti-aliasing blends edges, so the core is what is counted).
int CountColour(const cv::Mat& img, const Color& c) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += std::abs(p[0] - c.b) + std::abs(p[1] - c.g) + std::abs(p[2] - c.r) < 30;
    }
  return n;
}

TEST(Figure, DrawsSeriesInTheirColoursAndSavesAPng) {
  FigureOptions options;
  options.title = "test figure";
  options.x_label = "x";
  options.y_label = "y";
  Figure fig(options);
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) x.push_back(i / 10.0), y.push_back(std::sin(i / 10.0));
  fig.AddLine(x, y, "sine");
  fig.AddScatter({1, 2, 3}, {0.5, -0.5, 0}, "points");
  fig.AddHistogram({0.1, 0.2, 0.2, 0.3, 0.9}, 5, "hist");
  const cv::Mat img = fig.Render();
  EXPECT_EQ(img.cols, options.width);
  EXPECT_EQ(img.rows, options.height);
  EXPECT_GT(CountColour(img, PaletteColor(0)), 300);  // line
  EXPECT_GT(CountColour(img, PaletteColor(1)), 30);   // markers

  testing::TempDir dir;
  const std::string path = dir.file("fig.png");
  fig.Save(path);
  const cv::Mat back = cv::imread(path);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, options.width);
  EXPECT_THROW(fig.Save(dir.file("no/such/folder/fig.png")), InputError);
}

TEST(Figure, EqualAspectKeepsACircleRound) {
  FigureOptions options;
  options.equal_aspect = true;
  options.width = 900;
  options.height = 500;
  options.grid = false;
  options.legend = LegendPosition::kNone;
  Figure fig(options);
  std::vector<double> x, y;
  for (int i = 0; i <= 360; ++i)
    x.push_back(std::cos(i * M_PI / 180)), y.push_back(std::sin(i * M_PI / 180));
  fig.AddLine(x, y);
  const cv::Mat img = fig.Render();
  // The drawn circle's bounding box is square.
  int x0 = img.cols, x1 = 0, y0 = img.rows, y1 = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      const Color k = PaletteColor(0);
      if (std::abs(p[0] - k.b) + std::abs(p[1] - k.g) + std::abs(p[2] - k.r) < 30)
        x0 = std::min(x0, c), x1 = std::max(x1, c), y0 = std::min(y0, r), y1 = std::max(y1, r);
    }
  ASSERT_GT(x1, x0);
  EXPECT_NEAR(static_cast<double>(x1 - x0), static_cast<double>(y1 - y0), 3.0);
}

TEST(Figure, EmptyFigureStillRenders) {
  const cv::Mat img = Figure().Render();
  EXPECT_FALSE(img.empty());
}

}  // namespace
}  // namespace hgi::report
