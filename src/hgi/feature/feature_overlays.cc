#include "hgi/feature/feature_overlays.h"

#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace hgi::feature {

namespace {

const cv::Scalar kGreen(60, 220, 60), kBlue(255, 140, 40), kYellow(0, 220, 255), kRed(40, 40, 240);
const cv::Scalar kMagenta(255, 60, 255), kWhite(255, 255, 255), kBlack(0, 0, 0);
constexpr int kMarkerRadius = 3;
constexpr double kHeatmapWeight = 0.55;  // share of the colour map in the blend
constexpr double kDimmedImage = 0.6;     // brightness of the image under salient keypoints

cv::Mat ToBgr(const cv::Mat& gray, double brightness = 1.0) {
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, gray.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
  if (brightness != 1.0) bgr.convertTo(bgr, -1, brightness);
  return bgr;
}

// Lines of text with a dark outline, legible on any background, scaled to the image width.
void Legend(cv::Mat& image, const std::vector<std::string>& lines) {
  constexpr double kPixelsPerScale = 2200;      // a 100-character line fills a 1241 px image
  constexpr int kLineHeight = 30, kMargin = 6;  // px at scale 1
  const double scale = std::max(0.4, image.cols / kPixelsPerScale);
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 1.5)));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const cv::Point origin(kMargin,
                           static_cast<int>(kLineHeight * scale * double(i + 1)) + kMargin);
    cv::putText(image, lines[i], origin, cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, thickness + 2,
                cv::LINE_AA);
    cv::putText(image, lines[i], origin, cv::FONT_HERSHEY_SIMPLEX, scale, kWhite, thickness,
                cv::LINE_AA);
  }
}

// Identifies a keypoint across the raw, filtered and merged sets by its position, to a
// quarter pixel (the sets hold copies of the same keypoints).
std::pair<int, int> PixelKey(const cv::KeyPoint& kp) {
  constexpr float kSubpixels = 4;
  return {cvRound(kp.pt.x * kSubpixels), cvRound(kp.pt.y * kSubpixels)};
}

}  // namespace

cv::Mat DrawGeometricOverlay(const cv::Mat& gray, const HgiFrame& frame) {
  cv::Mat out = ToBgr(gray);
  const FrameGeometric& centre = frame.triple[1];
  std::set<std::pair<int, int>> filtered, merged;
  for (const auto& kp : centre.filtered.keypoints) filtered.insert(PixelKey(kp));
  int from_neighbours = 0;
  for (std::size_t i = 0; i < frame.geometric.features.size(); ++i) {
    const cv::KeyPoint& kp = frame.geometric.features.keypoints[i];
    if (frame.geometric.source[i] == TripleSource::kCentre) {
      merged.insert(PixelKey(kp));
    } else {
      cv::circle(out, kp.pt, kMarkerRadius - 1, kBlue, cv::FILLED, cv::LINE_AA);
      ++from_neighbours;
    }
  }
  int discarded = 0, dropped = 0;
  for (const auto& kp : centre.raw.keypoints) {
    const auto key = PixelKey(kp);
    if (!filtered.count(key)) {
      cv::drawMarker(out, kp.pt, kRed, cv::MARKER_TILTED_CROSS, 2 * kMarkerRadius, 1, cv::LINE_AA);
      ++discarded;
    } else if (!merged.count(key)) {
      cv::circle(out, kp.pt, kMarkerRadius, kYellow, 1, cv::LINE_AA);
      ++dropped;
    } else {
      cv::circle(out, kp.pt, kMarkerRadius, kGreen, 1, cv::LINE_AA);
    }
  }
  Legend(out, {"frame " + std::to_string(frame.frame) + ": " + std::to_string(centre.raw.size()) +
                   " keypoints, diversity filter kept " + std::to_string(centre.filtered.size()) +
                   ", triple merge " + std::to_string(frame.geometric.features.size()),
               "green: merged " + std::to_string(merged.size()) + "  blue: merged from t-1/t+1 " +
                   std::to_string(from_neighbours),
               "yellow: dropped by merge " + std::to_string(dropped) +
                   "  red: diversity-discarded " + std::to_string(discarded)});
  return out;
}

cv::Mat DrawSalientOverlay(const cv::Mat& gray, const SalientFeatures& salient) {
  cv::Mat out = ToBgr(gray, kDimmedImage);
  for (const auto& kp : salient.keypoints)
    cv::circle(out, kp.pt, kMarkerRadius, kMagenta, 1, cv::LINE_AA);
  Legend(out,
         {"salient keypoints " + std::to_string(salient.keypoints.size()) + " (8x8 patches drawn " +
          std::to_string(salient.detection.patches_drawn) + ", without a pixel above threshold " +
          std::to_string(salient.detection.patches_without_keypoint) + ")"});
  return out;
}

cv::Mat DrawSaliencyOverlay(const cv::Mat& gray, const cv::Mat& saliency) {
  cv::Mat heat8, colour;
  saliency.convertTo(heat8, CV_8U, 255.0);
  cv::applyColorMap(heat8, colour, cv::COLORMAP_INFERNO);
  cv::Mat out;
  cv::addWeighted(colour, kHeatmapWeight, ToBgr(gray), 1.0 - kHeatmapWeight, 0, out);
  Legend(out, {"saliency heatmap (black 0 .. yellow 1)"});
  return out;
}

}  // namespace hgi::feature
