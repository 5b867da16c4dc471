// Backend choice for the HGI features: the learned model when it was asked for or found, the
// model-free fallback (SIFT, spectral residual) with a warning otherwise.

#include <spdlog/spdlog.h>

#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/util/error.h"

namespace hgi::feature {

namespace {

ModelSearch SearchFor(const std::string& cli_file, const char* cli_flag,
                      const std::string& settings_file, const char* settings_key,
                      const HgiFeatureSettings& settings, const ModelOptions& models) {
  ModelSearch search;
  if (!cli_file.empty()) {
    search.explicit_file = cli_file;
    search.explicit_from = cli_flag;
  } else if (!settings_file.empty()) {
    search.explicit_file = settings_file;
    search.explicit_from = settings_key;
  }
  if (!models.models_dir.empty()) {
    search.models_dir = models.models_dir;
    search.models_dir_from = "--models";
  } else if (!settings.models_dir.empty()) {
    search.models_dir = settings.models_dir;
    search.models_dir_from = "HGI.modelsDir";
  }
  return search;
}

std::string NotFoundHint(const char* flag, const char* file) {
  return std::string("give ") + flag + " FILE, or --models DIR / HGI.modelsDir / $" +
         kModelsEnvironmentVariable + " with " + file;
}

std::string Describe(const std::string& name, const ModelLocation& where) {
  return name + " (" + where.path + ", from " + where.origin + ")";
}

}  // namespace

ChosenBackend<GeometricExtractor> CreateGeometricExtractor(const HgiFeatureSettings& settings,
                                                           const ModelOptions& models) {
  const int max_keypoints = settings.superpoint.postprocess.max_keypoints;
  if (settings.geometric_backend == GeometricBackend::kSift)
    return {std::make_unique<SiftExtractor>(max_keypoints), "sift (HGI.SuperPoint.backend: sift)"};

  const ModelLocation where =
      LocateModel(kSuperPointModelFile,
                  SearchFor(models.superpoint_model, "--superpoint", settings.superpoint_model,
                            "HGI.SuperPoint.model", settings, models));
  const bool required =
      where.required || settings.geometric_backend == GeometricBackend::kSuperPoint;
  if (where.path.empty()) {
    if (required)
      throw InputError(
          "",
          std::string("HGI.SuperPoint.backend is superpoint but no SuperPoint model was found: ") +
              NotFoundHint("--superpoint", kSuperPointModelFile));
    spdlog::warn("no SuperPoint model found ({}); geometric features fall back to SIFT",
                 NotFoundHint("--superpoint", kSuperPointModelFile));
    return {std::make_unique<SiftExtractor>(max_keypoints),
            "sift (fallback: no SuperPoint model found)"};
  }
  try {
    auto extractor = std::make_unique<SuperPointDnnExtractor>(where.path, settings.superpoint);
    return {std::move(extractor), Describe("superpoint-dnn", where)};
  } catch (const InputError& e) {
    if (required) throw;
    spdlog::warn("{}; geometric features fall back to SIFT", e.what());
    return {std::make_unique<SiftExtractor>(max_keypoints),
            "sift (fallback: " + std::string(e.what()) + ")"};
  }
}

ChosenBackend<SaliencyModel> CreateSaliencyModel(const HgiFeatureSettings& settings,
                                                 const ModelOptions& models) {
  const auto fallback = [&](const std::string& why) {
    return ChosenBackend<SaliencyModel>{
        std::make_unique<SpectralResidualSaliency>(settings.spectral_residual),
        "spectral-residual (" + why + ")"};
  };
  if (settings.saliency_backend == SaliencyBackend::kSpectralResidual)
    return fallback("HGI.Saliency.backend: spectral");

  const ModelLocation where = LocateModel(
      kSaliencyModelFile, SearchFor(models.saliency_model, "--saliency", settings.saliency_model,
                                    "HGI.Saliency.model", settings, models));
  const bool required = where.required || settings.saliency_backend == SaliencyBackend::kOnnx;
  if (where.path.empty()) {
    if (required)
      throw InputError(
          "", std::string("HGI.Saliency.backend is onnx but no saliency model was found: ") +
                  NotFoundHint("--saliency", kSaliencyModelFile));
    spdlog::warn("no saliency model found ({}); saliency falls back to spectral residual",
                 NotFoundHint("--saliency", kSaliencyModelFile));
    return fallback("fallback: no saliency model found");
  }
  try {
    auto model = std::make_unique<OnnxSaliencyModel>(where.path, settings.onnx_saliency);
    const std::string name = model->name();
    return {std::move(model), Describe(name, where)};
  } catch (const InputError& e) {
    if (required) throw;
    spdlog::warn("{}; saliency falls back to spectral residual", e.what());
    return fallback("fallback: " + std::string(e.what()));
  }
}

}  // namespace hgi::feature
