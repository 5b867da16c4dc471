#include "test_data.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>

namespace hgi::testing {

namespace {
std::optional<std::string> FromEnv(const char* var, const std::string& relative) {
  const char* root = std::getenv(var);
  if (!root || !*root) return std::nullopt;
  const auto p = std::filesystem::path(root) / relative;
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p.string();
}
}  // namespace

std::optional<std::string> SharedData(const std::string& relative) { return FromEnv("HGI_DATA", relative); }
std::optional<std::string> SharedModel(const std::string& relative) { return FromEnv("HGI_MODELS", relative); }

ScopedEnv::ScopedEnv(const char* name, const std::string& value) : name_(name) {
  if (const char* old = std::getenv(name)) old_ = old;
  if (value.empty())
    unsetenv(name);
  else
    setenv(name, value.c_str(), 1);
}

ScopedEnv::~ScopedEnv() {
  if (old_)
    setenv(name_, old_->c_str(), 1);
  else
    unsetenv(name_);
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          ("hgi_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + "_" + std::to_string(rd() % 100000));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

int RunHgiSlam(const std::string& args, std::string* output) {
  const std::string cmd = std::string(HGI_SLAM_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace hgi::testing
