#pragma once
// SuperPoint through libtorch from TorchScript files written by tools/export_superpoint_torch.py:
// the float network, or the network statically quantised to int8 and run by PyTorch's oneDNN
// engine (issue 10: about 4x faster than float on one core with AVX-512 VNNI). Same contract as
// the ONNX file (gray/255 in, semi and desc out) and the same post-processing as the dnn
// backend. Compiled only when CMake finds libtorch; otherwise the class reports that it is
// unavailable and the backend choice falls back to OpenCV dnn.

#include <memory>
#include <stdexcept>
#include <string>

#include "hgi/feature/superpoint.h"

namespace hgi::feature {

/// Usual file names of the exported TorchScript models (never committed: the weights are
/// Magic Leap's, non-commercial research only).
inline constexpr const char* kSuperPointTorchFloatFile = "superpoint_v1_float.pt";
inline constexpr const char* kSuperPointTorchInt8File = "superpoint_v1_int8.pt";
/// Environment variable naming the folder of the exported TorchScript models.
inline constexpr const char* kTorchModelsEnvironmentVariable = "HGI_TORCH_MODELS";

/// Whether this build has the libtorch backend.
bool TorchSuperPointBuilt();
/// What a torch engine needs, as found on this build and CPU.
struct TorchSupport {
  bool built = false;  ///< this build has libtorch
  bool vnni = false;   ///< the CPU has AVX512-VNNI or AVX-VNNI
};
TorchSupport TorchSupportHere();
/// Why a torch engine cannot run with `support`, "" when it can: no libtorch in the build, or
/// for int8 a CPU without VNNI (AVX512-VNNI or AVX-VNNI), the int8 dot products oneDNN's int8
/// convolutions are fast with (float needs only libtorch).
std::string TorchSuperPointUnavailable(bool int8, const TorchSupport& support);
/// The same on this build and CPU.
std::string TorchSuperPointUnavailable(bool int8);

/// A backend that cannot run on this build or machine (the caller falls back).
class BackendUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SuperPointTorchExtractor final : public GeometricExtractor {
 public:
  /// Loads the TorchScript file (int8 files with the oneDNN quantised engine set first), sets
  /// libtorch's thread count to settings.threads and checks the outputs on a small input.
  /// Throws InputError naming the file when it is missing, unreadable or not a SuperPoint
  /// network, and BackendUnavailable when TorchSuperPointUnavailable(int8) is not empty.
  SuperPointTorchExtractor(const std::string& model_path, bool int8,
                           const SuperPointSettings& settings);
  ~SuperPointTorchExtractor() override;
  SuperPointTorchExtractor(const SuperPointTorchExtractor&) = delete;
  SuperPointTorchExtractor& operator=(const SuperPointTorchExtractor&) = delete;

  std::string name() const override { return int8_ ? "superpoint-torch-int8" : "superpoint-torch"; }
  int descriptorSize() const override { return descriptor_size_; }
  GeometricFeatures extract(const cv::Mat& gray, StageTimes* times = nullptr) override;

  /// Raw network outputs for a gray image already at a valid working size.
  SuperPointTensors infer(const cv::Mat& gray_working);
  const SuperPointSettings& settings() const { return settings_; }

 private:
  struct Module;  // the TorchScript module, kept out of this header (no torch includes)
  std::string path_;
  bool int8_;
  SuperPointSettings settings_;
  std::unique_ptr<Module> module_;
  int descriptor_size_ = 0;
};

}  // namespace hgi::feature
