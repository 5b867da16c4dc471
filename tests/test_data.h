#pragma once
// Access to the shared data and models (never copied into the repo), scratch folders and
// environment variables set for one test.
// Tests that need shared files call HGI_REQUIRE_DATA / HGI_REQUIRE_MODEL and skip with a
// clear message when HGI_DATA / HGI_MODELS are unset or the file is absent.

#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace hgi::testing {

/// $HGI_DATA/relative if the variable is set and the path exists.
std::optional<std::string> SharedData(const std::string& relative);
std::optional<std::string> SharedModel(const std::string& relative);

/// A fresh empty directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// Sets an environment variable (an empty value clears it) for one test, and restores it
/// afterwards; child processes (RunHgiSlam) inherit it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// Runs the hgi_slam executable with arguments; returns the exit code and fills stdout+stderr.
int RunHgiSlam(const std::string& args, std::string* output = nullptr);

/// The whole text of a file ("" when it cannot be read).
std::string ReadText(const std::string& path);

}  // namespace hgi::testing

#define HGI_REQUIRE_DATA(var, rel)                                                          \
  const auto var##_opt = ::hgi::testing::SharedData(rel);                                   \
  if (!var##_opt) GTEST_SKIP() << "shared data '" << rel << "' not found (set HGI_DATA)";   \
  const std::string var = *var##_opt

#define HGI_REQUIRE_MODEL(var, rel)                                                         \
  const auto var##_opt = ::hgi::testing::SharedModel(rel);                                  \
  if (!var##_opt) GTEST_SKIP() << "shared model '" << rel << "' not found (set HGI_MODELS)"; \
  const std::string var = *var##_opt
