// HgiFeatureSettings: the HGI.* settings keys, their defaults and their valid ranges.

#include "hgi/feature/hgi_features.h"
#include "hgi/util/error.h"

namespace hgi::feature {

namespace {

GeometricBackend ParseGeometricBackend(const std::string& origin, const std::string& name) {
  if (name == "auto") return GeometricBackend::kAuto;
  if (name == "superpoint") return GeometricBackend::kSuperPoint;
  if (name == "sift") return GeometricBackend::kSift;
  throw InputError(origin,
                   "HGI.SuperPoint.backend must be auto, superpoint or sift, not '" + name + "'");
}

SaliencyBackend ParseSaliencyBackend(const std::string& origin, const std::string& name) {
  if (name == "auto") return SaliencyBackend::kAuto;
  if (name == "onnx") return SaliencyBackend::kOnnx;
  if (name == "spectral") return SaliencyBackend::kSpectralResidual;
  throw InputError(origin,
                   "HGI.Saliency.backend must be auto, onnx or spectral, not '" + name + "'");
}

template <typename Parse>
auto ParseKey(const std::string& origin, const std::string& key, const std::string& value,
              Parse parse) {
  try {
    return parse(value);
  } catch (const InputError& e) {
    throw InputError(origin, key + ": " + e.what());
  }
}

void Require(bool ok, const std::string& origin, const std::string& what) {
  if (!ok) throw InputError(origin, what);
}

}  // namespace

std::string ToString(GeometricBackend backend) {
  switch (backend) {
    case GeometricBackend::kAuto:
      return "auto";
    case GeometricBackend::kSuperPoint:
      return "superpoint";
    case GeometricBackend::kSift:
      return "sift";
  }
  return "unknown";
}

std::string ToString(SaliencyBackend backend) {
  switch (backend) {
    case SaliencyBackend::kAuto:
      return "auto";
    case SaliencyBackend::kOnnx:
      return "onnx";
    case SaliencyBackend::kSpectralResidual:
      return "spectral";
  }
  return "unknown";
}

HgiFeatureSettings HgiFeatureSettings::FromSettings(const io::Settings& s) {
  HgiFeatureSettings h;
  const std::string& origin = s.path();
  h.models_dir = s.getString("HGI.modelsDir", h.models_dir);

  h.geometric_backend =
      ParseGeometricBackend(origin, s.getString("HGI.SuperPoint.backend", "auto"));
  h.superpoint_model = s.getString("HGI.SuperPoint.model", h.superpoint_model);
  h.superpoint.width = s.getInt("HGI.SuperPoint.width", h.superpoint.width);
  h.superpoint.engine = ParseSuperPointEngine(
      origin, s.getString("HGI.SuperPoint.engine", ToString(h.superpoint.engine)));
  h.superpoint.threads = s.getInt("HGI.SuperPoint.threads", h.superpoint.threads);
  h.superpoint.torch_model = s.getString("HGI.SuperPoint.torchModel", h.superpoint.torch_model);
  auto& pp = h.superpoint.postprocess;
  pp.confidence_threshold = s.getDouble("HGI.SuperPoint.threshold", pp.confidence_threshold);
  pp.nms_radius = s.getInt("HGI.SuperPoint.nmsRadius", pp.nms_radius);
  pp.border = s.getInt("HGI.SuperPoint.border", pp.border);
  pp.max_keypoints = s.getInt("HGI.SuperPoint.maxKeypoints", pp.max_keypoints);

  auto& d = h.diversity;
  d.T = s.getDouble("HGI.Diversity.T", d.T);
  d.N = s.getInt("HGI.Diversity.N", d.N);
  d.s_min = s.getDouble("HGI.Diversity.sMin", d.s_min);
  d.distance =
      ParseKey(origin, "HGI.Diversity.distance",
               s.getString("HGI.Diversity.distance", ToString(d.distance)), ParseDiversityDistance);

  h.saliency_backend = ParseSaliencyBackend(origin, s.getString("HGI.Saliency.backend", "auto"));
  h.saliency_model = s.getString("HGI.Saliency.model", h.saliency_model);
  auto& o = h.onnx_saliency;
  o.input_width = s.getInt("HGI.Saliency.inputWidth", o.input_width);
  o.input_height = s.getInt("HGI.Saliency.inputHeight", o.input_height);
  o.resize = ParseKey(origin, "HGI.Saliency.resize",
                      s.getString("HGI.Saliency.resize", ToString(o.resize)), ParseSaliencyResize);
  o.threads = s.getInt("HGI.Saliency.threads", o.threads);
  h.resized_saliency.width = s.getInt("HGI.Saliency.width", h.resized_saliency.width);
  h.spectral_residual.size = s.getInt("HGI.Saliency.spectralSize", h.spectral_residual.size);

  auto& k = h.salient_keypoints;
  k.max_keypoints = s.getInt("HGI.Salient.maxKeypoints", k.max_keypoints);
  k.patch_size = s.getInt("HGI.Salient.patchSize", k.patch_size);
  k.subdivisions = s.getInt("HGI.Salient.subdivisions", k.subdivisions);
  k.threshold_block = s.getInt("HGI.Salient.thresholdBlock", k.threshold_block);
  k.threshold_offset = s.getDouble("HGI.Salient.thresholdOffset", k.threshold_offset);
  k.level_factor = s.getDouble("HGI.Salient.levelFactor", k.level_factor);
  k.border = s.getInt("HGI.Salient.border", k.border);
  k.seed = static_cast<std::uint64_t>(s.getInt("HGI.Salient.seed", static_cast<int>(k.seed)));

  auto& sd = h.salient_descriptor;
  sd.blur_size = s.getInt("HGI.SalientDescriptor.blurSize", sd.blur_size);
  sd.smoothing_w = s.getDouble("HGI.SalientDescriptor.w", sd.smoothing_w);

  h.validate(origin);
  return h;
}

void HgiFeatureSettings::validate(const std::string& origin) const {
  const auto& pp = superpoint.postprocess;
  Require(superpoint.width >= 0 && superpoint.width % kSuperPointCell == 0, origin,
          "HGI.SuperPoint.width must be 0 (native) or a positive multiple of 8");
  Require(superpoint.threads >= 1, origin, "HGI.SuperPoint.threads must be at least 1");
  Require(pp.confidence_threshold > 0 && pp.confidence_threshold < 1, origin,
          "HGI.SuperPoint.threshold must lie in (0, 1)");
  Require(pp.nms_radius >= 0 && pp.border >= 0, origin,
          "HGI.SuperPoint.nmsRadius and border must be >= 0");
  Require(pp.max_keypoints >= 0, origin, "HGI.SuperPoint.maxKeypoints must be >= 0 (0 = all)");
  Require(diversity.T > 0 && diversity.N >= 0, origin, "HGI.Diversity.T must be > 0 and N >= 0");
  Require(diversity.s_min >= -1 && diversity.s_min <= 1, origin,
          "HGI.Diversity.sMin must lie in [-1, 1]");
  Require(onnx_saliency.input_width > 0 && onnx_saliency.input_height > 0, origin,
          "HGI.Saliency.inputWidth and inputHeight must be positive");
  Require(onnx_saliency.threads >= 0, origin,
          "HGI.Saliency.threads must be >= 0 (0 = OpenCV's default)");
  Require(resized_saliency.width >= 0 && resized_saliency.width % kSaliencyInputMultiple == 0,
          origin, "HGI.Saliency.width must be 0 (the original 640x480) or a positive multiple of 32");
  Require(spectral_residual.size > 0, origin, "HGI.Saliency.spectralSize must be positive");
  const auto& k = salient_keypoints;
  Require(k.max_keypoints >= 0, origin, "HGI.Salient.maxKeypoints must be >= 0");
  Require(k.subdivisions >= 0 && k.patch_size >= (1 << k.subdivisions), origin,
          "HGI.Salient.patchSize must be at least 2^subdivisions");
  Require(k.threshold_block > 0, origin, "HGI.Salient.thresholdBlock must be positive");
  Require(k.level_factor > 0 && k.level_factor <= 1, origin,
          "HGI.Salient.levelFactor must lie in (0, 1]");
  Require(k.border >= kSalientRegion / 2, origin,
          "HGI.Salient.border must be at least 8 (half the descriptor region)");
  Require(salient_descriptor.blur_size > 0 && salient_descriptor.blur_size % 2 == 1, origin,
          "HGI.SalientDescriptor.blurSize must be a positive odd number");
  Require(salient_descriptor.smoothing_w >= 0 && salient_descriptor.smoothing_w < 1, origin,
          "HGI.SalientDescriptor.w must lie in [0, 1)");
}

}  // namespace hgi::feature
