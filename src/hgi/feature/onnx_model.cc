#include "hgi/feature/onnx_model.h"

#include <filesystem>
#include <fstream>

#include "hgi/util/error.h"

namespace hgi::feature {

cv::dnn::Net LoadOnnxModel(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw InputError(path, "model file not found");
  if (!fs::is_regular_file(path)) throw InputError(path, "model path is not a file");
  if (!std::ifstream(path, std::ios::binary).good())
    throw InputError(path, "model file is not readable");
  cv::dnn::Net net;
  try {
    QuietOpenCvLog quiet;
    net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    throw InputError(path,
                     "cannot load ONNX model (truncated or not ONNX?): " + std::string(e.err));
  }
  if (net.empty()) throw InputError(path, "cannot load ONNX model: the network is empty");
  return net;
}

}  // namespace hgi::feature
