#include "hgi/feature/superpoint_torch.h"

#include <strings.h>

#include <cstdlib>

#include <spdlog/spdlog.h>

#include "hgi/util/error.h"

#ifdef HGI_WITH_TORCH
#include <ATen/Parallel.h>
#include <torch/script.h>
#endif

namespace hgi::feature {

namespace {

bool CpuHasVnni() {
#if defined(__x86_64__) || defined(__i386__)
  return __builtin_cpu_supports("avx512vnni") || __builtin_cpu_supports("avxvnni");
#else
  return false;
#endif
}

}  // namespace

TorchSupport TorchSupportHere() { return {TorchSuperPointBuilt(), CpuHasVnni()}; }

std::string TorchSuperPointUnavailable(bool int8, const TorchSupport& support) {
  if (!support.built) return "this build has no libtorch (install libtorch-dev and rebuild)";
  if (int8 && !support.vnni)
    return "the CPU lacks AVX512-VNNI and AVX-VNNI, so int8 would not beat float";
  return "";
}

std::string TorchSuperPointUnavailable(bool int8) {
  return TorchSuperPointUnavailable(int8, TorchSupportHere());
}

#ifdef HGI_WITH_TORCH

bool TorchSuperPointBuilt() { return true; }

struct SuperPointTorchExtractor::Module {
  torch::jit::script::Module net;
};

namespace {

// The first line of a libtorch error (the rest is a C++ backtrace).
std::string FirstLine(const c10::Error& e) {
  const std::string what = e.what_without_backtrace();
  return what.substr(0, what.find('\n'));
}

cv::Mat ToBlob(const at::Tensor& t) {
  const at::Tensor c = t.to(torch::kFloat32).contiguous();
  std::vector<int> sizes(c.sizes().begin(), c.sizes().end());
  return cv::Mat(static_cast<int>(sizes.size()), sizes.data(), CV_32F, c.data_ptr<float>()).clone();
}

}  // namespace

SuperPointTorchExtractor::SuperPointTorchExtractor(const std::string& model_path, bool int8,
                                                   const SuperPointSettings& settings)
    : path_(model_path), int8_(int8), settings_(settings), module_(std::make_unique<Module>()) {
  if (const std::string why = TorchSuperPointUnavailable(int8_); !why.empty())
    throw BackendUnavailable(why);
  // Quantised weights are repacked at load time for the engine set now.
  if (int8_) at::globalContext().setQEngine(at::QEngine::ONEDNN);
  at::set_num_threads(settings_.threads);
  // libgomp reads the policy once, at load time, so it can only be pointed out here.
  const char* wait_policy = std::getenv("OMP_WAIT_POLICY");
  if (settings_.threads > 1 && (!wait_policy || strcasecmp(wait_policy, "passive") != 0))
    spdlog::warn("HGI.SuperPoint.threads {}: libtorch's OpenMP threads spin while they wait, "
                 "taking CPU from tracking and mapping; set OMP_WAIT_POLICY=PASSIVE (measured "
                 "up to 10x faster on a loaded machine, docs/BENCHMARKS.md)",
                 settings_.threads);
  try {
    module_->net = torch::jit::load(path_);
    module_->net.eval();
  } catch (const c10::Error& e) {
    throw InputError(path_, "not a TorchScript file libtorch can load: " + FirstLine(e));
  }
  SuperPointTensors probe;
  try {
    probe = infer(cv::Mat::zeros(kSuperPointProbeSide, kSuperPointProbeSide, CV_8U));
  } catch (const c10::Error& e) {
    throw InputError(path_, "not a SuperPoint TorchScript model (needs input [1,1,H,W] and "
                            "outputs (semi, desc)): " + FirstLine(e));
  }
  descriptor_size_ = SuperPointProbeDescriptorSize(probe, path_);
}

SuperPointTorchExtractor::~SuperPointTorchExtractor() = default;

SuperPointTensors SuperPointTorchExtractor::infer(const cv::Mat& gray_working) {
  CV_Assert(gray_working.type() == CV_8U && gray_working.cols % kSuperPointCell == 0 &&
            gray_working.rows % kSuperPointCell == 0);
  cv::Mat input;
  gray_working.convertTo(input, CV_32F, 1.0 / 255.0);  // the ONNX file's gray/255
  c10::InferenceMode no_autograd;
  const at::Tensor x =
      torch::from_blob(input.ptr<float>(), {1, 1, input.rows, input.cols}, torch::kFloat32);
  const c10::IValue out = module_->net.forward({x});
  if (!out.isTuple() || out.toTupleRef().elements().size() != 2)
    throw c10::Error({__func__, __FILE__, static_cast<uint32_t>(__LINE__)},
                     "the model does not return two tensors");
  const auto& outputs = out.toTupleRef().elements();
  return {ToBlob(outputs[0].toTensor()), ToBlob(outputs[1].toTensor())};
}

GeometricFeatures SuperPointTorchExtractor::extract(const cv::Mat& gray, StageTimes* times) {
  return ExtractSuperPoint(
      gray, settings_, [this](const cv::Mat& working) { return infer(working); }, times);
}

#else  // no libtorch in this build

bool TorchSuperPointBuilt() { return false; }

struct SuperPointTorchExtractor::Module {};

SuperPointTorchExtractor::SuperPointTorchExtractor(const std::string& model_path, bool int8,
                                                   const SuperPointSettings& settings)
    : path_(model_path), int8_(int8), settings_(settings) {
  throw BackendUnavailable(TorchSuperPointUnavailable(int8_));
}

SuperPointTorchExtractor::~SuperPointTorchExtractor() = default;

SuperPointTensors SuperPointTorchExtractor::infer(const cv::Mat&) {
  throw BackendUnavailable(TorchSuperPointUnavailable(int8_));
}

GeometricFeatures SuperPointTorchExtractor::extract(const cv::Mat&, StageTimes*) {
  throw BackendUnavailable(TorchSuperPointUnavailable(int8_));
}

#endif

}  // namespace hgi::feature
