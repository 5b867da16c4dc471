#include "hgi/report/plot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "hgi/report/plot_canvas.h"
#include "hgi/util/error.h"

namespace hgi::report {

using canvas::Bgr;
using canvas::DrawAxes;
using canvas::DrawBars;
using canvas::DrawGrid;
using canvas::DrawLegend;
using canvas::DrawLine;
using canvas::DrawScatter;
using canvas::kGap;
using canvas::kLabelFont;
using canvas::kMarginBottom;
using canvas::kMarginRight;
using canvas::kMarginTopPlain;
using canvas::kMarginTopTitle;
using canvas::kMinArea;
using canvas::kPadFraction;
using canvas::kTickLength;
using canvas::kTickPixelSpacing;
using canvas::kWhite;
using canvas::Layout;
using canvas::LegendEntry;
using canvas::Mapping;
using canvas::MaxLabelWidth;
using canvas::TextSize;

namespace {
bool Finite(double v) { return std::isfinite(v); }
}  // namespace

Color PaletteColor(std::size_t i) {
  static const std::array<Color, 10> kTab10 = {{{31, 119, 180},
                                                {255, 127, 14},
                                                {44, 160, 44},
                                                {214, 39, 40},
                                                {148, 103, 189},
                                                {140, 86, 75},
                                                {227, 119, 194},
                                                {127, 127, 127},
                                                {188, 189, 34},
                                                {23, 190, 207}}};
  return kTab10[i % kTab10.size()];
}

Figure::Figure(FigureOptions options) : options_(std::move(options)) {}

Color Figure::NextColor() { return PaletteColor(colours_used_++); }

Figure& Figure::AddLine(LineSeries series) {
  if (!series.color) series.color = NextColor();
  lines_.push_back(std::move(series));
  return *this;
}

Figure& Figure::AddLine(std::vector<double> x, std::vector<double> y, std::string label) {
  LineSeries s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.label = std::move(label);
  return AddLine(std::move(s));
}

Figure& Figure::AddScatter(ScatterSeries series) {
  if (!series.color) series.color = NextColor();
  scatters_.push_back(std::move(series));
  return *this;
}

Figure& Figure::AddScatter(std::vector<double> x, std::vector<double> y, std::string label) {
  ScatterSeries s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.label = std::move(label);
  return AddScatter(std::move(s));
}

Figure& Figure::AddBars(BarSeries series) {
  if (series.edges.size() != series.heights.size() + 1)
    throw std::invalid_argument("bar series needs one more edge than heights");
  if (!series.color) series.color = NextColor();
  bars_.push_back(std::move(series));
  return *this;
}

Figure& Figure::AddHistogram(const std::vector<double>& values, int bins, std::string label,
                             std::optional<std::pair<double, double>> range) {
  if (bins < 1) throw std::invalid_argument("a histogram needs at least one bin");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (Finite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (range) std::tie(lo, hi) = *range;
  if (!(lo < hi)) {  // empty or constant data: one unit-wide range around it
    lo = Finite(lo) ? lo - 0.5 : 0.0;
    hi = lo + 1.0;
  }
  BarSeries s;
  s.label = std::move(label);
  s.heights.assign(static_cast<std::size_t>(bins), 0.0);
  for (int k = 0; k <= bins; ++k) s.edges.push_back(lo + (hi - lo) * k / bins);
  for (double v : values) {
    if (!Finite(v) || v < lo || v > hi) continue;
    const int k = std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins));
    s.heights[static_cast<std::size_t>(k)] += 1;
  }
  return AddBars(std::move(s));
}

Figure::Bounds Figure::DataBounds() const {
  const double inf = std::numeric_limits<double>::infinity();
  Bounds b{inf, -inf, inf, -inf};
  const auto add = [&](double x, double y) {
    if (!Finite(x) || !Finite(y)) return;
    b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
    b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
  };
  for (const auto& s : lines_)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) add(s.x[i], s.y[i]);
  for (const auto& s : scatters_)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) add(s.x[i], s.y[i]);
  for (const auto& s : bars_)
    for (std::size_t k = 0; k < s.heights.size(); ++k) {
      add(s.edges[k], 0.0);
      add(s.edges[k + 1], s.heights[k]);
    }
  if (!(b.x0 <= b.x1)) b = {0, 1, 0, 1};  // no data
  const auto pad = [](double& lo, double& hi) {
    const double span = hi - lo;
    const double p = span > 0 ? span * kPadFraction : std::max(0.5, std::abs(lo) * kPadFraction);
    lo -= p, hi += p;
  };
  pad(b.x0, b.x1);
  pad(b.y0, b.y1);
  if (!bars_.empty() && b.y0 < 0 && b.y0 > -(b.y1 - b.y0)) b.y0 = 0;  // bars stand on the axis
  if (options_.x_range) std::tie(b.x0, b.x1) = *options_.x_range;
  if (options_.y_range) std::tie(b.y0, b.y1) = *options_.y_range;
  return b;
}

cv::Mat Figure::Render() const {
  cv::Mat img(options_.height, options_.width, CV_8UC3, kWhite);
  Layout l;
  const int top = options_.title.empty() ? kMarginTopPlain : kMarginTopTitle;
  const int height = std::max(kMinArea, options_.height - top - kMarginBottom);
  const Bounds data = DataBounds();
  Bounds b = data;
  const int label_room =
      options_.y_label.empty() ? 0 : TextSize("Ay", kLabelFont).height + 2 * kGap;
  // The widest y tick label sets the left margin, which sets the area width, which (with an
  // equal aspect) can widen the y range and so change the labels: a second pass settles it.
  l.y_ticks = NiceTicks(b.y0, b.y1, std::max(2, height / kTickPixelSpacing));
  for (int pass = 0; pass < 2; ++pass) {
    const int left = kGap + label_room + MaxLabelWidth(l.y_ticks) + kGap + kTickLength;
    l.area = cv::Rect(left, top, std::max(kMinArea, options_.width - left - kMarginRight), height);
    b = data;
    if (options_.equal_aspect) {
      // Widen the range of the axis that has room so that both share one scale.
      const double sx = l.area.width / (b.x1 - b.x0), sy = l.area.height / (b.y1 - b.y0);
      if (sx > sy) {
        const double half = 0.5 * l.area.width / sy, mid = 0.5 * (b.x0 + b.x1);
        b.x0 = mid - half, b.x1 = mid + half;
      } else {
        const double half = 0.5 * l.area.height / sx, mid = 0.5 * (b.y0 + b.y1);
        b.y0 = mid - half, b.y1 = mid + half;
      }
    }
    l.y_ticks = NiceTicks(b.y0, b.y1, std::max(2, height / kTickPixelSpacing));
  }
  l.map = Mapping{b.x0, b.x1, b.y0, b.y1, l.area.width, l.area.height};
  l.x_ticks = NiceTicks(b.x0, b.x1, std::max(2, l.area.width / kTickPixelSpacing));

  cv::Mat plot = img(l.area);
  if (options_.grid) DrawGrid(plot, l);
  std::vector<LegendEntry> legend;
  std::vector<canvas::SeriesPoints> xy;
  std::vector<std::vector<double>> bar_centres;  // bars count for the legend placement too
  bar_centres.reserve(2 * bars_.size());
  for (const auto& s : bars_) {
    DrawBars(plot, l, s);
    if (!s.label.empty()) legend.push_back({s.label, Bgr(*s.color), LegendEntry::kBox});
    std::vector<double> cx, cy;
    for (std::size_t k = 0; k < s.heights.size(); ++k) {
      cx.push_back(0.5 * (s.edges[k] + s.edges[k + 1]));
      cy.push_back(0.5 * s.heights[k]);
    }
    bar_centres.push_back(std::move(cx));
    bar_centres.push_back(std::move(cy));
  }
  for (std::size_t k = 0; k + 1 < bar_centres.size(); k += 2)
    xy.emplace_back(&bar_centres[k], &bar_centres[k + 1]);
  for (const auto& s : lines_) {
    DrawLine(plot, l, s);
    if (!s.label.empty()) legend.push_back({s.label, Bgr(*s.color), LegendEntry::kLine});
    xy.emplace_back(&s.x, &s.y);
  }
  for (const auto& s : scatters_) {
    DrawScatter(plot, l, s);
    if (!s.label.empty())
      legend.push_back({s.label, Bgr(*s.color), LegendEntry::kMarker, s.marker});
    xy.emplace_back(&s.x, &s.y);
  }
  DrawAxes(img, l, options_);

  DrawLegend(plot, l, legend, xy, options_.legend);
  return img;
}

void Figure::Save(const std::string& path) const {
  const cv::Mat img = Render();
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(path, "folder does not exist");
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("cannot write image: ") + e.what());
  }
  if (!ok) throw InputError(path, "cannot write image (is the extension .png?)");
}

}  // namespace hgi::report
