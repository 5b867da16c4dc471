#include "hgi/feature/superpoint_postprocess.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hgi/util/error.h"

namespace hgi::feature {

namespace {

// Channel-plane view of a [1,C,H,W] blob.
const float* Plane(const cv::Mat& blob, int channel) { return blob.ptr<float>(0, channel); }

void CheckBlob(const cv::Mat& blob, int channels, const char* name) {
  CV_Assert(blob.type() == CV_32F && blob.dims == 4 && blob.size[0] == 1);
  if (channels > 0 && blob.size[1] != channels)
    CV_Error(cv::Error::StsBadSize,
             std::string("SuperPoint ") + name + " has the wrong channel count");
}

struct Candidate {
  int x, y;
  float confidence;
};

}  // namespace

int SuperPointProbeDescriptorSize(const SuperPointTensors& probe, const std::string& path) {
  const int cells = kSuperPointProbeSide / kSuperPointCell;
  const auto has_shape = [&](const cv::Mat& m, int channels) {
    return m.dims == 4 && m.size[0] == 1 && (channels == 0 || m.size[1] == channels) &&
           m.size[2] == cells && m.size[3] == cells;
  };
  if (!has_shape(probe.semi, kSuperPointSemiChannels) || !has_shape(probe.desc, 0))
    throw InputError(path,
                     "not a SuperPoint model: expected semi [1,65,H/8,W/8] and desc [1,D,H/8,W/8]");
  return probe.desc.size[1];
}

cv::Mat SuperPointHeatmap(const cv::Mat& semi) {
  CheckBlob(semi, kSuperPointSemiChannels, "semi");
  const int hc = semi.size[2], wc = semi.size[3];
  const int cells = hc * wc;
  cv::Mat heatmap(hc * kSuperPointCell, wc * kSuperPointCell, CV_32F);
  std::vector<float> logits(kSuperPointSemiChannels);
  for (int cell = 0; cell < cells; ++cell) {
    for (int c = 0; c < kSuperPointSemiChannels; ++c) logits[c] = Plane(semi, c)[cell];
    // Subtracting the maximum keeps exp() finite; it cancels in the ratio.
    const float top = *std::max_element(logits.begin(), logits.end());
    float sum = 0;
    for (float& v : logits) sum += (v = std::exp(v - top));
    const int y0 = (cell / wc) * kSuperPointCell, x0 = (cell % wc) * kSuperPointCell;
    for (int c = 0; c + 1 < kSuperPointSemiChannels; ++c)
      heatmap.at<float>(y0 + c / kSuperPointCell, x0 + c % kSuperPointCell) = logits[c] / sum;
  }
  return heatmap;
}

std::vector<cv::KeyPoint> SuperPointKeypoints(const cv::Mat& heatmap,
                                              const SuperPointPostprocessSettings& s) {
  CV_Assert(heatmap.type() == CV_32F);
  std::vector<Candidate> candidates;
  for (int y = 0; y < heatmap.rows; ++y) {
    const float* row = heatmap.ptr<float>(y);
    for (int x = 0; x < heatmap.cols; ++x)
      if (row[x] >= s.confidence_threshold) candidates.push_back({x, y, row[x]});
  }
  // Row-major scan order breaks ties, so the result does not depend on the sort.
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& a, const Candidate& b) { return a.confidence > b.confidence; });

  cv::Mat suppressed = cv::Mat::zeros(heatmap.size(), CV_8U);
  const int r = std::max(0, s.nms_radius);
  std::vector<cv::KeyPoint> keypoints;
  for (const Candidate& c : candidates) {
    if (suppressed.at<uchar>(c.y, c.x)) continue;
    const cv::Rect box =
        cv::Rect(c.x - r, c.y - r, 2 * r + 1, 2 * r + 1) & cv::Rect({}, heatmap.size());
    suppressed(box).setTo(1);
    const bool inside = c.x >= s.border && c.x < heatmap.cols - s.border && c.y >= s.border &&
                        c.y < heatmap.rows - s.border;
    if (!inside) continue;
    keypoints.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y),
                           static_cast<float>(kSuperPointCell), -1.f, c.confidence);
    if (s.max_keypoints > 0 && static_cast<int>(keypoints.size()) >= s.max_keypoints) break;
  }
  return keypoints;
}

cv::Mat SampleSuperPointDescriptors(const cv::Mat& desc,
                                    const std::vector<cv::KeyPoint>& keypoints) {
  CheckBlob(desc, 0, "desc");
  const int dims = desc.size[1], hc = desc.size[2], wc = desc.size[3];
  // Dense descriptors normalised per cell (the network's own last step, absent from the file).
  cv::Mat cells(hc * wc, dims, CV_32F);
  for (int c = 0; c < dims; ++c) {
    const float* plane = Plane(desc, c);
    for (int i = 0; i < hc * wc; ++i) cells.at<float>(i, c) = plane[i];
  }
  NormalizeRowsL2(cells);

  const float half_cell = (kSuperPointCell - 1) / 2.0f;
  cv::Mat out(static_cast<int>(keypoints.size()), dims, CV_32F);
  for (int k = 0; k < out.rows; ++k) {
    const cv::Point2f& p = keypoints[static_cast<std::size_t>(k)].pt;
    const float u = std::clamp((p.x - half_cell) / kSuperPointCell, 0.f, float(wc - 1));
    const float v = std::clamp((p.y - half_cell) / kSuperPointCell, 0.f, float(hc - 1));
    const int u0 = std::min(static_cast<int>(u), wc - 1),
              v0 = std::min(static_cast<int>(v), hc - 1);
    const int u1 = std::min(u0 + 1, wc - 1), v1 = std::min(v0 + 1, hc - 1);
    const float fu = u - float(u0), fv = v - float(v0);
    const float w00 = (1 - fu) * (1 - fv), w01 = fu * (1 - fv), w10 = (1 - fu) * fv, w11 = fu * fv;
    const float* d00 = cells.ptr<float>(v0 * wc + u0);
    const float* d01 = cells.ptr<float>(v0 * wc + u1);
    const float* d10 = cells.ptr<float>(v1 * wc + u0);
    const float* d11 = cells.ptr<float>(v1 * wc + u1);
    float* dst = out.ptr<float>(k);
    for (int c = 0; c < dims; ++c)
      dst[c] = w00 * d00[c] + w01 * d01[c] + w10 * d10[c] + w11 * d11[c];
  }
  NormalizeRowsL2(out);
  return out;
}

GeometricFeatures PostprocessSuperPoint(const SuperPointTensors& tensors,
                                        const SuperPointPostprocessSettings& settings) {
  GeometricFeatures f;
  f.keypoints = SuperPointKeypoints(SuperPointHeatmap(tensors.semi), settings);
  f.descriptors = SampleSuperPointDescriptors(tensors.desc, f.keypoints);
  return f;
}

}  // namespace hgi::feature
