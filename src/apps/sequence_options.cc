#include "apps/sequence_options.h"

#include "hgi/util/error.h"

namespace hgi::apps {

void AddSequenceOptions(CLI::App* cmd, SequenceOptions* o) {
  cmd->add_option("--layout", o->layout, "Dataset layout: auto, kitti, euroc, tum, folder, video")
      ->capture_default_str();
  cmd->add_option("--gt", o->ground_truth, "Ground-truth trajectory (KITTI, TUM or EuRoC format)");
  cmd->add_option("--times", o->times, "KITTI times.txt when not beside the images");
  cmd->add_option("--settings", o->settings, "Settings YAML (ORB-SLAM2 keys accepted)");
  cmd->add_option("--fps", o->fps, "Frame rate of an image folder or video");
}

std::unique_ptr<io::FrameSource> OpenSequence(const std::string& path, const SequenceOptions& o) {
  io::SourceOptions so;
  so.layout = io::ParseLayout(o.layout);
  so.ground_truth_path = o.ground_truth;
  so.times_path = o.times;
  so.fps = o.fps;
  return io::OpenFrameSource(path, so);
}

std::optional<ResolvedCamera> ResolveCamera(io::FrameSource& source, const SequenceOptions& o) {
  const cv::Size size = source.imageSize();
  if (!o.settings.empty()) {
    const io::Settings settings = io::Settings::Load(o.settings);
    if (auto cam = io::CameraFromSettings(settings)) {
      if (cam->width == 0) {
        cam->width = size.width;
        cam->height = size.height;
      } else if (cam->width != size.width || cam->height != size.height) {
        throw InputError(o.settings, "camera is " + std::to_string(cam->width) + "x" + std::to_string(cam->height) +
                                         " but the images are " + std::to_string(size.width) + "x" +
                                         std::to_string(size.height));
      }
      return ResolvedCamera{*cam, o.settings};
    }
    throw InputError(o.settings, "no Camera.fx in settings file");
  }
  if (auto cam = source.camera()) {
    cam->width = size.width;
    cam->height = size.height;
    return ResolvedCamera{*cam, "sequence calibration"};
  }
  return std::nullopt;
}

}  // namespace hgi::apps
