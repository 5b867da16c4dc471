#include "hgi/report/plot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hgi/report/axis_ticks.h"
#include "hgi/util/error.h"

namespace hgi::report {

namespace {

// Layout in pixels and text sizes (Hershey simplex scale factors), chosen to read well at the
// default 900 x 650 size.
constexpr int kMarginRight = 24, kMarginBottom = 62, kMinArea = 10;
constexpr int kGap = 6;  // between a label and what it labels
constexpr int kMarginTopTitle = 44, kMarginTopPlain = 20;
constexpr double kTickFont = 0.45, kLabelFont = 0.55, kTitleFont = 0.65, kLegendFont = 0.5;
constexpr int kTickLength = 5;
constexpr int kTickPixelSpacing = 90;  // about one tick per this many pixels
constexpr double kPadFraction = 0.04;  // empty border around the data, as a fraction of range
constexpr int kSubpixelBits = 4;       // cv::line fixed-point shift for smooth lines
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

const cv::Scalar kBlack(0, 0, 0), kWhite(255, 255, 255), kGrid(225, 225, 225);
const cv::Scalar kLegendFrame(180, 180, 180);

cv::Scalar Bgr(const Color& c) { return cv::Scalar(c.b, c.g, c.r); }

bool Finite(double v) { return std::isfinite(v); }

cv::Size TextSize(const std::string& text, double scale, int* baseline = nullptr) {
  int b = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, 1, &b);
  if (baseline) *baseline = b;
  return s;
}

void PutText(cv::Mat& img, const std::string& text, cv::Point origin, double scale,
             const cv::Scalar& colour = kBlack) {
  cv::putText(img, text, origin, kFont, scale, colour, 1, cv::LINE_AA);
}

// Maps data coordinates to pixel coordinates of the plot area (y grows downwards).
struct Mapping {
  double x0, x1, y0, y1;
  int w, h;
  cv::Point2d operator()(double x, double y) const {
    return {(x - x0) / (x1 - x0) * w, (y1 - y) / (y1 - y0) * h};
  }
};

cv::Point Fixed(const cv::Point2d& p) {
  constexpr double kScale = 1 << kSubpixelBits;
  return {static_cast<int>(std::lround(p.x * kScale)), static_cast<int>(std::lround(p.y * kScale))};
}

bool Near(const cv::Point2d& p, int w, int h) {
  // Points far outside the area are skipped rather than overflowing the fixed-point maths.
  constexpr double kLimit = 1e5;
  return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) < kLimit + w &&
         std::abs(p.y) < kLimit + h;
}

void DrawMarker(cv::Mat& img, cv::Point2d c, Marker marker, int r, bool filled,
                const cv::Scalar& colour) {
  const int fill = filled ? cv::FILLED : 1;
  const cv::Point p(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y)));
  switch (marker) {
    case Marker::kCircle:
      cv::circle(img, p, r, colour, fill, cv::LINE_AA);
      break;
    case Marker::kSquare:
      cv::rectangle(img, p - cv::Point(r, r), p + cv::Point(r, r), colour, fill, cv::LINE_AA);
      break;
    case Marker::kTriangle: {
      std::vector<cv::Point> tri = {p + cv::Point(0, -r), p + cv::Point(r, r),
                                    p + cv::Point(-r, r)};
      if (filled)
        cv::fillConvexPoly(img, tri, colour, cv::LINE_AA);
      else
        cv::polylines(img, tri, true, colour, 1, cv::LINE_AA);
      break;
    }
    case Marker::kCross:
      cv::line(img, p + cv::Point(-r, -r), p + cv::Point(r, r), colour, 2, cv::LINE_AA);
      cv::line(img, p + cv::Point(-r, r), p + cv::Point(r, -r), colour, 2, cv::LINE_AA);
      break;
  }
}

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

namespace {

struct Layout {
  cv::Rect area;  // the plot area inside the axes frame
  Mapping map;
  AxisTicks x_ticks, y_ticks;
};

int MaxLabelWidth(const AxisTicks& ticks) {
  int width = 0;
  for (double v : ticks.values)
    width = std::max(width, TextSize(FormatTick(v, ticks.decimals, ticks.step), kTickFont).width);
  return width;
}

void DrawGrid(cv::Mat& plot, const Layout& l) {
  for (double v : l.x_ticks.values) {
    const int x = static_cast<int>(std::lround(l.map(v, 0).x));
    cv::line(plot, {x, 0}, {x, l.area.height}, kGrid, 1);
  }
  for (double v : l.y_ticks.values) {
    const int y = static_cast<int>(std::lround(l.map(0, v).y));
    cv::line(plot, {0, y}, {l.area.width, y}, kGrid, 1);
  }
}

void DrawBars(cv::Mat& plot, const Layout& l, const BarSeries& s) {
  cv::Mat overlay = plot.clone();
  for (std::size_t k = 0; k < s.heights.size(); ++k) {
    const cv::Point2d p0 = l.map(s.edges[k], 0.0), p1 = l.map(s.edges[k + 1], s.heights[k]);
    if (!Near(p0, l.area.width, l.area.height) || !Near(p1, l.area.width, l.area.height)) continue;
    cv::rectangle(overlay, cv::Point(static_cast<int>(p0.x), static_cast<int>(p0.y)),
                  cv::Point(static_cast<int>(p1.x), static_cast<int>(p1.y)), Bgr(*s.color),
                  cv::FILLED);
  }
  cv::addWeighted(overlay, s.opacity, plot, 1.0 - s.opacity, 0.0, plot);
}

void DrawLine(cv::Mat& plot, const Layout& l, const LineSeries& s) {
  const cv::Scalar colour = Bgr(*s.color);
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 1; i < n; ++i) {
    if (!Finite(s.x[i - 1]) || !Finite(s.y[i - 1]) || !Finite(s.x[i]) || !Finite(s.y[i]))
      continue;  // a NaN breaks the line
    const cv::Point2d a = l.map(s.x[i - 1], s.y[i - 1]), c = l.map(s.x[i], s.y[i]);
    if (!Near(a, l.area.width, l.area.height) || !Near(c, l.area.width, l.area.height)) continue;
    cv::line(plot, Fixed(a), Fixed(c), colour, s.thickness, cv::LINE_AA, kSubpixelBits);
  }
  if (n == 1 && Finite(s.x[0]) && Finite(s.y[0]))
    DrawMarker(plot, l.map(s.x[0], s.y[0]), Marker::kCircle, s.thickness, true, colour);
}

void DrawScatter(cv::Mat& plot, const Layout& l, const ScatterSeries& s) {
  for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
    if (!Finite(s.x[i]) || !Finite(s.y[i])) continue;
    const cv::Point2d p = l.map(s.x[i], s.y[i]);
    if (Near(p, l.area.width, l.area.height))
      DrawMarker(plot, p, s.marker, s.radius, s.filled, Bgr(*s.color));
  }
}

void DrawAxes(cv::Mat& img, const Layout& l, const FigureOptions& o) {
  const cv::Rect& a = l.area;
  cv::rectangle(img, a, kBlack, 1);
  for (double v : l.x_ticks.values) {
    const int x = a.x + static_cast<int>(std::lround(l.map(v, 0).x));
    cv::line(img, {x, a.y + a.height}, {x, a.y + a.height + kTickLength}, kBlack, 1);
    const std::string text = FormatTick(v, l.x_ticks.decimals, l.x_ticks.step);
    const cv::Size ts = TextSize(text, kTickFont);
    PutText(img, text, {x - ts.width / 2, a.y + a.height + kTickLength + kGap + ts.height},
            kTickFont);
  }
  for (double v : l.y_ticks.values) {
    const int y = a.y + static_cast<int>(std::lround(l.map(0, v).y));
    cv::line(img, {a.x - kTickLength, y}, {a.x, y}, kBlack, 1);
    const std::string text = FormatTick(v, l.y_ticks.decimals, l.y_ticks.step);
    const cv::Size ts = TextSize(text, kTickFont);
    PutText(img, text, {a.x - kTickLength - kGap - ts.width, y + ts.height / 2}, kTickFont);
  }
  if (!o.title.empty()) {
    const cv::Size ts = TextSize(o.title, kTitleFont);
    PutText(img, o.title, {a.x + (a.width - ts.width) / 2, a.y - 2 * kGap - 4}, kTitleFont);
  }
  if (!o.x_label.empty()) {
    const cv::Size ts = TextSize(o.x_label, kLabelFont);
    PutText(img, o.x_label, {a.x + (a.width - ts.width) / 2, img.rows - 2 * kGap}, kLabelFont);
  }
  if (!o.y_label.empty()) {
    // Drawn horizontally on a strip, then turned a quarter to read bottom to top.
    int baseline = 0;
    const cv::Size ts = TextSize(o.y_label, kLabelFont, &baseline);
    cv::Mat strip(ts.height + baseline + 4, ts.width + 4, CV_8UC3, kWhite);
    PutText(strip, o.y_label, {2, ts.height + 2}, kLabelFont);
    cv::Mat turned;
    cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    const cv::Rect dst(kGap, a.y + (a.height - turned.rows) / 2, turned.cols, turned.rows);
    if ((dst & cv::Rect(0, 0, img.cols, img.rows)) == dst) turned.copyTo(img(dst));
  }
}

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  enum { kLine, kMarker, kBox } kind;
  Marker marker = Marker::kCircle;
};

// Number of data points of all series that fall into `box` (pixel coordinates of the area).
std::size_t PointsInside(
    const cv::Rect& box, const Layout& l,
    const std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>>& xy) {
  std::size_t covered = 0;
  for (const auto& [xs, ys] : xy)
    for (std::size_t i = 0; i < std::min(xs->size(), ys->size()); ++i) {
      const cv::Point2d q = l.map((*xs)[i], (*ys)[i]);
      covered +=
          Near(q, 0, 0) && box.contains(cv::Point(static_cast<int>(q.x), static_cast<int>(q.y)));
    }
  return covered;
}

}  // namespace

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
  std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>> xy;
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
  if (legend.empty() || options_.legend == LegendPosition::kNone) return img;

  constexpr int kPad = 8, kSample = 26, kRowGap = 6, kLegendMarker = 5;
  int text_width = 0, row = 0;
  for (const auto& e : legend) {
    const cv::Size ts = TextSize(e.label, kLegendFont);
    text_width = std::max(text_width, ts.width);
    row = std::max(row, ts.height);
  }
  row += kRowGap;
  const int box_w = kPad * 3 + kSample + text_width;
  const int box_h = kPad * 2 + row * static_cast<int>(legend.size()) - kRowGap;
  const auto corner = [&](LegendPosition p) {
    const bool right = p == LegendPosition::kTopRight || p == LegendPosition::kBottomRight;
    const bool bottom = p == LegendPosition::kBottomRight || p == LegendPosition::kBottomLeft;
    return cv::Rect(right ? l.area.width - box_w - kPad : kPad,
                    bottom ? l.area.height - box_h - kPad : kPad, box_w, box_h);
  };
  LegendPosition where = options_.legend;
  if (where == LegendPosition::kBest) {
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (LegendPosition p : {LegendPosition::kTopRight, LegendPosition::kTopLeft,
                             LegendPosition::kBottomRight, LegendPosition::kBottomLeft}) {
      const std::size_t covered = PointsInside(corner(p), l, xy);
      if (covered < fewest) fewest = covered, where = p;
    }
  }
  const cv::Rect box = corner(where);
  cv::rectangle(plot, box, kWhite, cv::FILLED);
  cv::rectangle(plot, box, kLegendFrame, 1);
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const auto& e = legend[k];
    const int cy = box.y + kPad + row * static_cast<int>(k) + (row - kRowGap) / 2;
    const int sx = box.x + kPad;
    switch (e.kind) {
      case LegendEntry::kLine:
        cv::line(plot, {sx, cy}, {sx + kSample, cy}, e.colour, 2, cv::LINE_AA);
        break;
      case LegendEntry::kMarker:
        DrawMarker(plot, cv::Point2d(sx + kSample / 2.0, cy), e.marker, kLegendMarker, true,
                   e.colour);
        break;
      case LegendEntry::kBox:
        cv::rectangle(plot, {sx + 4, cy - 5}, {sx + kSample - 4, cy + 5}, e.colour, cv::FILLED);
        break;
    }
    const cv::Size ts = TextSize(e.label, kLegendFont);
    PutText(plot, e.label, {sx + kSample + kPad, cy + ts.height / 2}, kLegendFont);
  }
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
