#include <filesystem>

#include "hgi/io/euroc_source.h"
#include "hgi/io/folder_source.h"
#include "hgi/io/frame_source.h"
#include "hgi/io/kitti_source.h"
#include "hgi/io/tum_source.h"
#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::io {

Layout ParseLayout(const std::string& name) {
  if (name == "auto") return Layout::kAuto;
  if (name == "kitti") return Layout::kKitti;
  if (name == "euroc") return Layout::kEuroc;
  if (name == "tum") return Layout::kTum;
  if (name == "folder") return Layout::kFolder;
  if (name == "video") return Layout::kVideo;
  throw InputError("", "unknown layout '" + name + "' (expected auto, kitti, euroc, tum, folder or video)");
}

std::string ToString(Layout layout) {
  switch (layout) {
    case Layout::kAuto: return "auto";
    case Layout::kKitti: return "kitti";
    case Layout::kEuroc: return "euroc";
    case Layout::kTum: return "tum";
    case Layout::kFolder: return "folder";
    case Layout::kVideo: return "video";
  }
  return "unknown";
}

namespace {
std::string Normalise(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}
}  // namespace

Layout DetectLayout(const std::string& raw) {
  const std::string path = Normalise(raw);
  if (!fs::exists(path)) throw InputError(path, "no such file or folder");
  if (VideoSource::Matches(path)) return Layout::kVideo;
  if (fs::is_regular_file(path)) throw InputError(path, "not a sequence folder or a video file");
  if (KittiSource::Matches(path)) return Layout::kKitti;
  if (EurocSource::Matches(path)) return Layout::kEuroc;
  if (TumSource::Matches(path)) return Layout::kTum;
  if (FolderSource::Matches(path)) return Layout::kFolder;
  if (fs::is_empty(path)) throw InputError(path, "folder is empty");
  throw InputError(path, "no known sequence layout (KITTI image_0+times.txt, EuRoC mav0/cam0/data.csv, TUM rgb.txt, "
                         "images, or a video file)");
}

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& raw, const SourceOptions& options) {
  const std::string path = Normalise(raw);
  const Layout layout = options.layout == Layout::kAuto ? DetectLayout(path) : options.layout;
  switch (layout) {
    case Layout::kKitti: return std::make_unique<KittiSource>(path, options);
    case Layout::kEuroc: return std::make_unique<EurocSource>(path, options);
    case Layout::kTum: return std::make_unique<TumSource>(path, options);
    case Layout::kFolder: return std::make_unique<FolderSource>(path, options);
    case Layout::kVideo: return std::make_unique<VideoSource>(path, options);
    case Layout::kAuto: break;
  }
  throw InputError(path, "cannot open sequence");
}

}  // namespace hgi::io
