// Backend choice for the HGI features: the learned model when it was asked for or found, the
// model-free fallback (SIFT, spectral residual) with a warning otherwise.

#include <cstdlib>
#include <filesystem>
#include <optional>

#include <spdlog/spdlog.h>

#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/superpoint_torch.h"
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

// The TorchScript file for the torch engines: HGI.SuperPoint.torchModel (required), else the
// models folder given by --models or HGI.modelsDir when it holds the file, else
// $HGI_TORCH_MODELS, else $HGI_MODELS. The TorchScript files are derived (tools/), so they
// usually live apart from the ONNX folder that --models names: that folder must not hide them.
ModelLocation LocateTorchModel(const char* file, const HgiFeatureSettings& settings,
                               const ModelOptions& models) {
  const ModelSearch search = SearchFor("", "", settings.superpoint.torch_model,
                                       "HGI.SuperPoint.torchModel", settings, models);
  if (!search.explicit_file.empty()) return LocateModel(file, search);
  if (!search.models_dir.empty())
    if (ModelLocation where = LocateModel(file, search); !where.path.empty()) return where;
  const char* env = std::getenv(kTorchModelsEnvironmentVariable);
  if (env && *env && std::filesystem::is_directory(env)) {
    ModelSearch torch_dir;
    torch_dir.models_dir = env;
    torch_dir.models_dir_from = std::string("$") + kTorchModelsEnvironmentVariable;
    if (ModelLocation where = LocateModel(file, torch_dir); !where.path.empty()) return where;
  }
  return LocateModel(file, search);
}

// SuperPoint on libtorch when the engine asks for it and it can run; otherwise nothing, with
// the reason in `why_not`. A TorchScript file named directly that does not load is an error.
std::optional<ChosenBackend<GeometricExtractor>> TryTorchSuperPoint(
    const HgiFeatureSettings& settings, const ModelOptions& models, std::string* why_not) {
  const SuperPointEngine engine = settings.superpoint.engine;
  if (engine == SuperPointEngine::kDnn) return std::nullopt;
  // auto: an ONNX file named directly (--superpoint, HGI.SuperPoint.model) asks for dnn.
  if (engine == SuperPointEngine::kAuto && settings.superpoint.torch_model.empty() &&
      (!models.superpoint_model.empty() || !settings.superpoint_model.empty()))
    return std::nullopt;
  const bool int8 = engine != SuperPointEngine::kTorch;
  const char* file = int8 ? kSuperPointTorchInt8File : kSuperPointTorchFloatFile;
  if (std::string why = TorchSuperPointUnavailable(int8); !why.empty()) {
    *why_not = why;
    return std::nullopt;
  }
  const ModelLocation where = LocateTorchModel(file, settings, models);
  if (where.path.empty()) {
    *why_not = std::string("no ") + file + " found (HGI.SuperPoint.torchModel, $" +
               kTorchModelsEnvironmentVariable +
               " or the models folder; tools/export_superpoint_torch.py writes it)";
    return std::nullopt;
  }
  try {
    auto extractor =
        std::make_unique<SuperPointTorchExtractor>(where.path, int8, settings.superpoint);
    const std::string name = extractor->name() + ", " +
                             std::to_string(settings.superpoint.threads) + " thread(s)";
    return ChosenBackend<GeometricExtractor>{std::move(extractor), Describe(name, where)};
  } catch (const InputError& e) {
    if (where.required) throw;
    *why_not = e.what();
  } catch (const BackendUnavailable& e) {
    *why_not = e.what();
  }
  return std::nullopt;
}

}  // namespace

bool UsesResizedSaliency(const HgiFeatureSettings& settings, const ModelLocation& where) {
  const OnnxSaliencySettings original;
  const auto& o = settings.onnx_saliency;
  return !where.required && settings.resized_saliency.width > 0 &&
         o.input_width == original.input_width && o.input_height == original.input_height &&
         o.resize == SaliencyResize::kLetterbox;
}

std::vector<std::string> ResizedSaliencyDirs(const ModelLocation& where) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv(kTorchModelsEnvironmentVariable); env && *env)
    dirs.emplace_back(env);
  // The build's own derived-models folder (build/models beside build/src/hgi_slam and
  // build/tests), where tools/make_saliency_models.sh writes by default.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / "models").string());
  if (!where.path.empty()) dirs.push_back(std::filesystem::path(where.path).parent_path().string());
  return dirs;
}

ChosenBackend<GeometricExtractor> CreateGeometricExtractor(const HgiFeatureSettings& settings,
                                                           const ModelOptions& models) {
  const int max_keypoints = settings.superpoint.postprocess.max_keypoints;
  if (settings.geometric_backend == GeometricBackend::kSift)
    return {std::make_unique<SiftExtractor>(max_keypoints), "sift (HGI.SuperPoint.backend: sift)"};

  std::string torch_why_not;
  if (auto torch = TryTorchSuperPoint(settings, models, &torch_why_not)) return std::move(*torch);
  std::string dnn_note;
  if (!torch_why_not.empty()) {
    const SuperPointEngine engine = settings.superpoint.engine;
    const std::string engine_name =
        ToString(engine == SuperPointEngine::kAuto ? SuperPointEngine::kTorchInt8 : engine);
    dnn_note = "; " + engine_name + " unavailable: " + torch_why_not;
    if (engine == SuperPointEngine::kAuto)
      spdlog::info("SuperPoint: {} unavailable ({}); using OpenCV dnn float", engine_name,
                   torch_why_not);
    else
      spdlog::warn("SuperPoint: HGI.SuperPoint.engine {} unavailable ({}); falling back to "
                   "OpenCV dnn float",
                   engine_name, torch_why_not);
  }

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
    return {std::move(extractor), Describe("superpoint-dnn", where) + dnn_note};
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
    if (!UsesResizedSaliency(settings, where)) return {std::move(model), Describe(name, where)};
    const int width = settings.resized_saliency.width;
    return {std::make_unique<AspectSaliencyModel>(
                std::move(model), ResizedSaliencyDirs(where), settings.resized_saliency,
                settings.onnx_saliency.threads),
            Describe(name, where) + "; a resized copy at width " + std::to_string(width) +
                " for the image's aspect when found (HGI.Saliency.width)"};
  } catch (const InputError& e) {
    if (required) throw;
    spdlog::warn("{}; saliency falls back to spectral residual", e.what());
    return fallback("fallback: " + std::string(e.what()));
  }
}

}  // namespace hgi::feature
