#include "hgi/feature/model_discovery.h"

#include <cstdlib>
#include <filesystem>

#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::feature {

ModelLocation LocateModel(const std::string& file_name, const ModelSearch& search) {
  if (!search.explicit_file.empty()) {
    if (!fs::exists(search.explicit_file))
      throw InputError(search.explicit_file,
                       "model file not found (given by " + search.explicit_from + ")");
    return {search.explicit_file, true, search.explicit_from};
  }
  std::string dir = search.models_dir;
  std::string origin = search.models_dir_from;
  if (!dir.empty()) {
    if (!fs::is_directory(dir))
      throw InputError(dir, "models folder not found (given by " + search.models_dir_from + ")");
  } else if (search.use_environment) {
    const char* env = std::getenv(kModelsEnvironmentVariable);
    if (env && *env && fs::is_directory(env)) {
      dir = env;
      origin = std::string("$") + kModelsEnvironmentVariable;
    }
  }
  if (dir.empty()) return {};
  const fs::path candidate = fs::path(dir) / file_name;
  if (!fs::exists(candidate)) return {"", false, origin};
  return {candidate.string(), false, origin};
}

}  // namespace hgi::feature
