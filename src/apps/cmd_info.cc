// `hgi_slam info PATH`: what a sequence holds (layout, frames, resolution, rate, calibration,
// ground truth), or what a settings file sets.

#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/sequence_options.h"
#include "hgi/feature/orb_settings.h"
#include "hgi/io/frame_source.h"
#include "hgi/io/settings.h"

namespace hgi::apps {

namespace {

struct InfoOptions {
  std::string path;
  SequenceOptions sequence;
  std::string json_path;
};

void RunInfo(const InfoOptions& o) {
  auto source = OpenSequence(o.path, o.sequence);
  const cv::Size size = source->imageSize();
  const auto camera = ResolveCamera(*source, o.sequence);
  const double duration = source->size() > 1 ? source->timestamp(source->size() - 1) - source->timestamp(0) : 0.0;
  const auto& gt = source->groundTruth();

  std::cout << "path:         " << source->path() << "\n"
            << "layout:       " << io::ToString(source->layout()) << "\n"
            << "frames:       " << source->size() << "\n"
            << "resolution:   " << size.width << "x" << size.height << "\n"
            << "rate:         " << source->fps() << " Hz (" << duration << " s)\n"
            << "calibration:  " << (camera ? camera->camera.describe() + " (" + camera->origin + ")" : "none") << "\n"
            << "ground truth: ";
  if (gt.empty()) std::cout << "none\n";
  else
    std::cout << gt.size() << " of " << source->size() << " frames, " << gt.length() << " m, from "
              << source->groundTruthPath() << "\n";

  if (!o.json_path.empty()) {
    nlohmann::json j;
    j["path"] = source->path();
    j["layout"] = io::ToString(source->layout());
    j["frames"] = source->size();
    j["width"] = size.width;
    j["height"] = size.height;
    j["fps"] = source->fps();
    j["duration_s"] = duration;
    if (camera) {
      j["camera"] = {{"fx", camera->camera.fx}, {"fy", camera->camera.fy}, {"cx", camera->camera.cx},
                     {"cy", camera->camera.cy}, {"distortion", geometry::ToString(camera->camera.distortion)},
                     {"coefficients", camera->camera.coeffs}, {"origin", camera->origin}};
    }
    j["ground_truth"] = {{"poses", gt.size()}, {"length_m", gt.length()}, {"path", source->groundTruthPath()}};
    std::ofstream(o.json_path) << j.dump(2) << "\n";
  }
}

}  // namespace

void RegisterInfoCommand(CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Show what a sequence holds: layout, frames, calibration, ground truth");
  cmd->add_option("path", opts->path, "Sequence folder (KITTI, EuRoC, TUM, images) or video file")->required();
  AddSequenceOptions(cmd, &opts->sequence);
  cmd->add_option("--json", opts->json_path, "Also write the summary as JSON");
  cmd->callback([opts] { RunInfo(*opts); });
}

}  // namespace hgi::apps
