#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>

#include <unistd.h>

#include "hgi/feature/hgi_features.h"
#include "hgi/feature/model_discovery.h"
#include "hgi/feature/superpoint_torch.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::feature {
namespace {

namespace fs = std::filesystem;

// Sets or clears $HGI_MODELS for one test and restores it afterwards. $HGI_TORCH_MODELS is
// cleared too: these tests are about the ONNX files (superpoint_torch_test.cc has the rest).
class ScopedModelsEnv {
 public:
  explicit ScopedModelsEnv(const std::string& value) : models_(kModelsEnvironmentVariable, value) {}

 private:
  testing::ScopedEnv torch_{kTorchModelsEnvironmentVariable, ""};
  testing::ScopedEnv models_;
};

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelDiscovery, ExplicitFileMustExist) {
  ModelSearch search;
  search.explicit_file = "/nonexistent/sp.onnx";
  search.explicit_from = "--superpoint";
  const std::string e = ErrorOf([&] { LocateModel(kSuperPointModelFile, search); });
  EXPECT_NE(e.find("/nonexistent/sp.onnx"), std::string::npos) << e;
  EXPECT_NE(e.find("--superpoint"), std::string::npos) << e;
}

TEST(ModelDiscovery, SearchOrderIsFolderThenEnvironment) {
  testing::TempDir a, b;
  std::ofstream(a.file(kSuperPointModelFile)) << "x";
  std::ofstream(b.file(kSuperPointModelFile)) << "x";
  ScopedModelsEnv env(b.path().string());
  ModelSearch search;
  ModelLocation where = LocateModel(kSuperPointModelFile, search);
  EXPECT_EQ(where.path, b.file(kSuperPointModelFile));
  EXPECT_FALSE(where.required);
  EXPECT_EQ(where.origin, "$HGI_MODELS");

  search.models_dir = a.path().string();
  search.models_dir_from = "--models";
  where = LocateModel(kSuperPointModelFile, search);
  EXPECT_EQ(where.path, a.file(kSuperPointModelFile));
  EXPECT_EQ(where.origin, "--models");

  // A file absent from the folder is not an error: the caller falls back.
  EXPECT_TRUE(LocateModel(kSaliencyModelFile, search).path.empty());
  // A folder that does not exist is.
  search.models_dir = a.file("nope");
  EXPECT_NE(
      ErrorOf([&] { LocateModel(kSuperPointModelFile, search); }).find("models folder not found"),
      std::string::npos);
}

TEST(ModelDiscovery, NothingFoundFallsBackToSiftAndSpectralResidual) {
  ScopedModelsEnv env("");
  const HgiFeatureSettings settings;
  const auto geometric = CreateGeometricExtractor(settings, {});
  EXPECT_EQ(geometric.backend->name(), "sift");
  EXPECT_NE(geometric.description.find("fallback"), std::string::npos);
  const auto saliency = CreateSaliencyModel(settings, {});
  EXPECT_EQ(saliency.backend->name(), "spectral-residual");
  EXPECT_NE(saliency.description.find("fallback"), std::string::npos);
}

TEST(ModelDiscovery, BrokenDiscoveredModelFallsBackButBrokenExplicitModelIsAnError) {
  testing::TempDir dir;
  std::ofstream(dir.file(kSuperPointModelFile)) << "not an onnx file";
  std::ofstream(dir.file(kSaliencyModelFile)) << "not an onnx file";
  ScopedModelsEnv env("");
  HgiFeatureSettings settings;
  ModelOptions models;
  models.models_dir = dir.path().string();
  EXPECT_EQ(CreateGeometricExtractor(settings, models).backend->name(), "sift");
  EXPECT_EQ(CreateSaliencyModel(settings, models).backend->name(), "spectral-residual");

  ModelOptions explicit_models;
  explicit_models.superpoint_model = dir.file(kSuperPointModelFile);
  explicit_models.saliency_model = dir.file(kSaliencyModelFile);
  EXPECT_NE(ErrorOf([&] {
              CreateGeometricExtractor(settings, explicit_models);
            }).find("cannot load ONNX"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf([&] { CreateSaliencyModel(settings, explicit_models); }).find("cannot load ONNX"),
      std::string::npos);

  // Asking for the learned backend without any model is an error too.
  settings.geometric_backend = GeometricBackend::kSuperPoint;
  settings.saliency_backend = SaliencyBackend::kOnnx;
  EXPECT_NE(ErrorOf([&] { CreateGeometricExtractor(settings, {}); }).find("no SuperPoint model"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { CreateSaliencyModel(settings, {}); }).find("no saliency model"),
            std::string::npos);
}

TEST(ModelDiscovery, SharedModelsAreFoundAndWrongShapesRejected) {
  HGI_REQUIRE_MODEL(superpoint, "superpoint_v1.onnx");
  HGI_REQUIRE_MODEL(saliency, "attention_center_saliency.onnx");
  ScopedModelsEnv env(fs::path(superpoint).parent_path().string());
  ModelOptions models;
  models.models_dir = fs::path(superpoint).parent_path().string();
  const HgiFeatureSettings settings;
  const auto geometric = CreateGeometricExtractor(settings, models);
  EXPECT_EQ(geometric.backend->name(), "superpoint-dnn");
  EXPECT_EQ(geometric.backend->descriptorSize(), 256);
  EXPECT_EQ(CreateSaliencyModel(settings, models).backend->name(),
            "onnx:attention_center_saliency.onnx");

  // Each model named where the other belongs: a clear error naming the file.
  ModelOptions swapped;
  swapped.superpoint_model = saliency;
  const std::string e = ErrorOf([&] { CreateGeometricExtractor(settings, swapped); });
  EXPECT_NE(e.find("not a SuperPoint model"), std::string::npos) << e;
  EXPECT_NE(e.find("attention_center_saliency.onnx"), std::string::npos) << e;
  swapped.saliency_model = superpoint;
  EXPECT_NE(ErrorOf([&] { CreateSaliencyModel(settings, swapped); }).find("not a saliency model"),
            std::string::npos);
}

TEST(ModelDiscovery, UnreadableExplicitModelIsAnError) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads every file";
  testing::TempDir dir;
  const std::string path = dir.file("locked.onnx");
  std::ofstream(path) << "x";
  fs::permissions(path, fs::perms::none);
  EXPECT_NE(ErrorOf([&] { SuperPointDnnExtractor(path, {}); }).find("not readable"),
            std::string::npos);
}

}  // namespace
}  // namespace hgi::feature
