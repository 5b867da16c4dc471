#include "hgi/feature/geometric_features.h"

namespace hgi::feature {

GeometricFeatures GeometricFeatures::select(const std::vector<int>& indices) const {
  GeometricFeatures out;
  out.keypoints.reserve(indices.size());
  out.descriptors.create(static_cast<int>(indices.size()), descriptors.cols, descriptors.type());
  for (std::size_t row = 0; row < indices.size(); ++row) {
    const int i = indices[row];
    out.keypoints.push_back(keypoints[static_cast<std::size_t>(i)]);
    descriptors.row(i).copyTo(out.descriptors.row(static_cast<int>(row)));
  }
  return out;
}

void NormalizeRowsL2(cv::Mat& rows) {
  CV_Assert(rows.type() == CV_32F);
  for (int r = 0; r < rows.rows; ++r) {
    cv::Mat row = rows.row(r);
    const double norm = cv::norm(row, cv::NORM_L2);
    if (norm > 0) row /= norm;
  }
}

}  // namespace hgi::feature
