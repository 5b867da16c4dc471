#pragma once
// A small PNG plotting utility drawn with OpenCV: one set of axes with ticks, grid and labels,
// line, scatter and bar (histogram) series, a legend, and an equal-aspect mode for trajectory
// top views. Used for PR curves, trajectories and similarity histograms.
//
//   report::FigureOptions options;
//   options.title = "PR curve";
//   report::Figure fig(options);
//   fig.AddLine(recall, precision, "HGI");
//   fig.Save("pr.png");

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace hgi::report {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// The i-th colour of a ten-colour qualitative palette (matplotlib's "tab10"), cycling.
Color PaletteColor(std::size_t i);

enum class Marker { kCircle, kSquare, kTriangle, kCross };
enum class LegendPosition { kBest, kTopRight, kTopLeft, kBottomRight, kBottomLeft, kNone };

struct LineSeries {
  std::vector<double> x, y;
  std::string label;           ///< empty: not shown in the legend
  std::optional<Color> color;  ///< default: the next palette colour
  int thickness = 2;
};

struct ScatterSeries {
  std::vector<double> x, y;
  std::string label;
  std::optional<Color> color;
  Marker marker = Marker::kCircle;
  int radius = 4;
  bool filled = true;
};

/// Bars over bins [edges[k], edges[k + 1]) with heights[k]: a histogram when the edges are
/// contiguous. Drawn semi-transparent so overlapping histograms stay readable.
struct BarSeries {
  std::vector<double> edges;
  std::vector<double> heights;
  std::string label;
  std::optional<Color> color;
  double opacity = 0.6;
};

struct FigureOptions {
  int width = 900;  ///< pixels
  int height = 650;
  std::string title, x_label, y_label;
  bool equal_aspect = false;  ///< one metre is as long on both axes (trajectory top views)
  std::optional<std::pair<double, double>> x_range, y_range;  ///< default: fit the data
  LegendPosition legend = LegendPosition::kBest;
  bool grid = true;
};

class Figure {
 public:
  explicit Figure(FigureOptions options = {});

  Figure& AddLine(LineSeries series);
  Figure& AddLine(std::vector<double> x, std::vector<double> y, std::string label = "");
  Figure& AddScatter(ScatterSeries series);
  Figure& AddScatter(std::vector<double> x, std::vector<double> y, std::string label = "");
  Figure& AddBars(BarSeries series);
  /// Histogram of `values` with `bins` equal bins over [lo, hi] (default: the data range).
  Figure& AddHistogram(const std::vector<double>& values, int bins, std::string label = "",
                       std::optional<std::pair<double, double>> range = std::nullopt);

  /// The figure as an 8-bit BGR image.
  cv::Mat Render() const;
  /// Writes a PNG; throws InputError when the file cannot be written.
  void Save(const std::string& path) const;

 private:
  struct Bounds {
    double x0, x1, y0, y1;
  };
  Bounds DataBounds() const;
  Color NextColor();

  FigureOptions options_;
  std::vector<LineSeries> lines_;
  std::vector<ScatterSeries> scatters_;
  std::vector<BarSeries> bars_;
  std::size_t colours_used_ = 0;
};

}  // namespace hgi::report
