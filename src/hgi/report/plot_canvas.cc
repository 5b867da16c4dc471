#include "hgi/report/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hgi::report::canvas {

namespace {

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225);
const cv::Scalar kLegendFrame(180, 180, 180);

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

cv::Size TextSize(const std::string& text, double scale, int* baseline) {
  int b = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, 1, &b);
  if (baseline) *baseline = b;
  return s;
}

namespace {

void PutText(cv::Mat& img, const std::string& text, cv::Point origin, double scale,
             const cv::Scalar& colour = kBlack) {
  cv::putText(img, text, origin, kFont, scale, colour, 1, cv::LINE_AA);
}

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

// Number of data points of all series that fall into `box` (pixel coordinates of the area).
namespace {

std::size_t PointsInside(const cv::Rect& box, const Layout& l,
                         const std::vector<SeriesPoints>& xy) {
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

void DrawLegend(cv::Mat& plot, const Layout& l, const std::vector<LegendEntry>& legend,
                const std::vector<SeriesPoints>& xy, LegendPosition where) {
  if (legend.empty() || where == LegendPosition::kNone) return;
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
}

}  // namespace hgi::report::canvas
