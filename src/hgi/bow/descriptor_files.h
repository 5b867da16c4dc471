#pragma once
// Descriptor files: one image's descriptors, one row each, for training vocabularies from
// descriptors computed elsewhere (Python, another extractor, a GPU run). Two formats:
//   .npy                NumPy array, 2-D, C order, dtype uint8 (orb: 32 columns, salient: 128)
//                       or float32 (superpoint: 256); write with numpy.save(path, array).
//   .yml .yml.gz .yaml .xml .xml.gz .json
//                       OpenCV FileStorage holding the matrix under the name "descriptors";
//                       write with cv::FileStorage(path, WRITE) << "descriptors" << mat.

#include <string>

#include <opencv2/core.hpp>

namespace hgi::bow {

bool IsDescriptorFile(const std::string& path);
/// Throws InputError naming the file and the problem.
cv::Mat ReadDescriptorFile(const std::string& path);
/// Writes CV_8U or CV_32F descriptors in the format the extension names.
void WriteDescriptorFile(const std::string& path, const cv::Mat& descriptors);

}  // namespace hgi::bow
