#pragma once
// Where the learned models come from. A model file named directly (command line or settings)
// is required: if it is missing, unreadable or of the wrong shape the run stops with an error
// naming the file. Otherwise the model is searched by its usual file name in the models folder
// (--models DIR, else the settings key HGI.modelsDir, else $HGI_MODELS); a model found that
// way that does not load, or no model at all, leads to the model-free fallback with a warning.

#include <optional>
#include <string>

namespace hgi::feature {

/// Usual file names, as in the shared models folder.
inline constexpr const char* kSuperPointModelFile = "superpoint_v1.onnx";
inline constexpr const char* kSaliencyModelFile = "attention_center_saliency.onnx";
/// Environment variable naming a models folder.
inline constexpr const char* kModelsEnvironmentVariable = "HGI_MODELS";

struct ModelSearch {
  std::string explicit_file;  ///< a model file named directly; "" = search
  std::string
      explicit_from;       ///< who named it, for messages ("--superpoint", "HGI.SuperPoint.model")
  std::string models_dir;  ///< --models DIR or HGI.modelsDir; "" = use $HGI_MODELS
  std::string models_dir_from;
  bool use_environment = true;  ///< search $HGI_MODELS when models_dir is empty
};

struct ModelLocation {
  std::string path;       ///< "" when no model was found
  bool required = false;  ///< named directly: a load failure is an error, not a fallback
  std::string origin;     ///< how it was found, for the summary ("--models /x", "$HGI_MODELS")
};

/// Finds `file_name` per the rules above. Throws InputError when a directly named file does not
/// exist or when a models folder given on the command line or in settings does not exist.
ModelLocation LocateModel(const std::string& file_name, const ModelSearch& search);

}  // namespace hgi::feature
