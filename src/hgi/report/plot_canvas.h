#pragma once
// Drawing primitives behind report::Figure (plot.h): layout constants, the data-to-pixel
// mapping, and one function per element (grid, series, axes, legend). Internal to the report
// module.

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "hgi/report/axis_ticks.h"
#include "hgi/report/plot.h"

namespace hgi::report::canvas {

// Layout in pixels and text sizes (Hershey simplex scale factors), chosen to read well at the
// default 900 x 650 size.
inline constexpr int kMarginRight = 24, kMarginBottom = 62, kMinArea = 10;
inline constexpr int kGap = 6;  // between a label and what it labels
inline constexpr int kMarginTopTitle = 44, kMarginTopPlain = 20;
inline constexpr double kTickFont = 0.45, kLabelFont = 0.55, kTitleFont = 0.65, kLegendFont = 0.5;
inline constexpr int kTickLength = 5;
inline constexpr int kTickPixelSpacing = 90;  // about one tick per this many pixels
inline constexpr double kPadFraction = 0.04;  // empty border around the data, fraction of range
inline constexpr int kSubpixelBits = 4;       // cv::line fixed-point shift for smooth lines
inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

inline const cv::Scalar kWhite(255, 255, 255);

inline cv::Scalar Bgr(const Color& c) { return cv::Scalar(c.b, c.g, c.r); }

cv::Size TextSize(const std::string& text, double scale, int* baseline = nullptr);

// Maps data coordinates to pixel coordinates of the plot area (y grows downwards).
struct Mapping {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  int w = 1, h = 1;
  cv::Point2d operator()(double x, double y) const {
    return {(x - x0) / (x1 - x0) * w, (y1 - y) / (y1 - y0) * h};
  }
};

struct Layout {
  cv::Rect area;  // the plot area inside the axes frame
  Mapping map;
  AxisTicks x_ticks, y_ticks;
};

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  enum { kLine, kMarker, kBox } kind;
  Marker marker = Marker::kCircle;
};

/// The x and y values of one series, for the legend placement.
using SeriesPoints = std::pair<const std::vector<double>*, const std::vector<double>*>;

int MaxLabelWidth(const AxisTicks& ticks);

// `plot` is the plot area's sub-image; DrawAxes draws on the whole image.
void DrawGrid(cv::Mat& plot, const Layout& l);
void DrawBars(cv::Mat& plot, const Layout& l, const BarSeries& s);
void DrawLine(cv::Mat& plot, const Layout& l, const LineSeries& s);
void DrawScatter(cv::Mat& plot, const Layout& l, const ScatterSeries& s);
void DrawAxes(cv::Mat& img, const Layout& l, const FigureOptions& o);
/// kBest puts the legend in the corner that covers the fewest data points.
void DrawLegend(cv::Mat& plot, const Layout& l, const std::vector<LegendEntry>& legend,
                const std::vector<SeriesPoints>& xy, LegendPosition where);

}  // namespace hgi::report::canvas
