// `hgi_slam sim`: renders a synthetic city along a trajectory (a KITTI/TUM/EuRoC ground-truth
// file or a built-in shape) and writes a KITTI-layout sequence with exact ground truth.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/commands.h"
#include "hgi/sim/clearance_check.h"
#include "hgi/sim/feature_check.h"
#include "hgi/sim/kitti_layout.h"
#include "hgi/sim/sequence_writer.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"
#include "hgi/util/error.h"

namespace hgi::apps {

namespace {

constexpr int kPhotoSide = 256;  // photos become square power-of-two poster textures

struct SimOptions {
  std::string poses, times, calib, format = "auto", shape, out, sequence, photos;
  double scale = 0.5;
  int width = 0, height = 0;  // full-resolution image size override
  double fx = 0, fy = 0, cx = -1, cy = -1, k1 = 0, k2 = 0;
  std::size_t frames = 0;
  std::vector<std::size_t> only;
  bool no_vehicles = false;
  bool check = false;
  bool check_clearance = false;
  sim::FeatureCheckSettings check_settings;
  sim::ShapeSettings shape_settings;
  sim::SimSettings sim;
};

std::vector<cv::Mat> LoadPhotos(const std::string& folder) {
  if (!std::filesystem::is_directory(folder)) throw InputError(folder, "not a folder");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> photos;
  for (const auto& f : files) {
    const cv::Mat img = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw InputError(f.string(), "unreadable or corrupt image");
    cv::Mat square;
    cv::resize(img, square, cv::Size(kPhotoSide, kPhotoSide), 0, 0, cv::INTER_AREA);
    photos.push_back(square);
  }
  if (photos.empty()) throw InputError(folder, "no images (png, jpg, bmp) in folder");
  return photos;
}

geometry::PinholeCamera MakeCamera(const SimOptions& o) {
  geometry::PinholeCamera cam = sim::KittiDefaultCamera();
  if (!o.calib.empty()) {
    cam = sim::ReadKittiCalib(o.calib);
    if ((o.width <= 0 || o.height <= 0) && (cam.width <= 0 || cam.height <= 0))
      throw InputError(o.calib, "not a KITTI camera: give the image size with --width --height");
  }
  if (o.width > 0) cam.width = o.width;
  if (o.height > 0) cam.height = o.height;
  if (o.fx > 0) cam.fx = o.fx;
  if (o.fy > 0) cam.fy = o.fy;
  if (o.cx >= 0) cam.cx = o.cx;
  if (o.cy >= 0) cam.cy = o.cy;
  if (o.k1 != 0 || o.k2 != 0) {
    cam.distortion = geometry::DistortionModel::kRadialTangential;
    cam.coeffs = {o.k1, o.k2, 0, 0, 0};
  }
  if (o.scale <= 0) throw InputError("", "sim: --scale must be positive");
  return o.scale == 1.0 ? cam : cam.scaled(o.scale);
}

/// Reads pairs of written frames back and prints their ORB RANSAC inlier statistics.
void CheckFeatures(const sim::SequenceWriteResult& r, const io::Trajectory& truth,
                   const sim::FeatureCheckSettings& settings) {
  io::Trajectory written = truth;
  written.poses.resize(r.frames);
  const auto load = [&](std::size_t i) {
    const std::string file =
        (std::filesystem::path(r.paths.image_dir) / sim::KittiImageName(i)).string();
    const cv::Mat img = cv::imread(file, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw InputError(file, "cannot read the written image back");
    return img;
  };
  const auto measure = [&](const char* kind, const std::vector<sim::FramePair>& pairs) {
    std::vector<int> counts;
    for (const auto& p : pairs)
      counts.push_back(sim::CountOrbInliers(load(p.a), load(p.b), settings));
    std::cout << "ORB F-RANSAC inliers, " << kind << ": " << sim::Describe(sim::Summarise(counts))
              << "\n";
  };
  measure("consecutive", sim::ConsecutivePairs(written, settings));
  measure("revisit", sim::RevisitPairs(written, settings));
  measure("unrelated", sim::UnrelatedPairs(written, settings));
}

/// Prints the frames whose view has ground of another level too close above the camera, or
/// whose camera is not at a sane height above its road (sim/clearance_check.h).
void CheckClearance(const sim::Simulator& simulator) {
  std::vector<geometry::SE3> poses;
  for (const auto& p : simulator.groundTruth().poses) poses.push_back(p.pose);
  const sim::ClearanceCheckSettings settings;
  const auto frames = sim::MeasureClearance(simulator.world(), poses, simulator.camera(), settings);
  std::size_t lowest = 0, closest = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].height < frames[lowest].height) lowest = i;
    if (frames[i].clearance < frames[closest].clearance) closest = i;
  }
  std::cout << "clearance check: " << frames.size() << " frames, "
            << sim::CountBadFrames(frames, settings) << " bad; separated road samples "
            << simulator.world().separatedSamples() << "; lowest camera " << frames[lowest].height
            << " m (frame " << lowest << "); nearest ground seen from below "
            << frames[closest].clearance << " m (frame " << closest << ")\n"
            << sim::DescribeBadFrames(frames, settings);
}

void RunSim(SimOptions o) {
  if (o.check && !o.only.empty())
    throw InputError("", "sim: --check needs every frame; it cannot be combined with --only");
  if (o.poses.empty() == o.shape.empty())
    throw InputError("", "sim: give either --poses FILE or --shape loop|eight|reverse");
  io::Trajectory trajectory;
  std::string sequence = o.sequence;
  if (!o.poses.empty()) {
    trajectory = sim::LoadRenderTrajectory(o.poses, o.times, io::ParseTrajectoryFormat(o.format),
                                           o.shape_settings.fps);
    if (sequence.empty()) sequence = sim::SequenceNameFor(o.poses);
  } else {
    o.shape_settings.shape = sim::ParseShape(o.shape);
    trajectory = sim::MakeShapeTrajectory(o.shape_settings);
  }
  if (sequence.empty()) sequence = "00";
  if (o.frames > 0 && o.frames < trajectory.size()) {
    // The world is still built from the whole trajectory, so a short render shows the same
    // city as the full one.
    spdlog::info("rendering the first {} of {} frames", o.frames, trajectory.size());
  }
  if (!o.photos.empty()) o.sim.textures.photos = LoadPhotos(o.photos);
  o.sim.vehicles.enabled = !o.no_vehicles;
  const geometry::PinholeCamera camera = MakeCamera(o);
  spdlog::info("camera {}", camera.describe());
  spdlog::info("trajectory: {} poses, {:.0f} m", trajectory.size(), trajectory.length());

  const sim::Simulator simulator(trajectory, camera, o.sim);
  const auto& world = simulator.world();
  if (o.check_clearance) {
    CheckClearance(simulator);
    return;
  }
  spdlog::info(
      "world: {} road chunks, {:.0f} m of road, {} buildings, {} parking slots, "
      "{} triangles, {} textures ({:.0f} MB)",
      world.roadChunks(), world.roadLength(), world.buildings().size(), world.parkingSlots().size(),
      world.triangles().size(), world.textures().size(),
      static_cast<double>(world.textures().bytes()) / 1e6);

  sim::SequenceWriteOptions write;
  write.root = o.out;
  write.sequence = sequence;
  write.frames = o.frames;
  write.threads = o.sim.threads;
  write.only = o.only;
  const sim::SequenceWriteResult r = sim::WriteKittiSequence(simulator, write);
  spdlog::info("wrote {} frames to {} in {:.1f} s ({:.1f} fps); ground truth {}", r.images,
               r.paths.sequence_dir, r.seconds, r.images / std::max(1e-9, r.seconds),
               r.paths.poses);
  if (o.check) CheckFeatures(r, simulator.groundTruth(), o.check_settings);
}

}  // namespace

void RegisterSimCommand(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sim", "Render a synthetic textured city along a trajectory into a KITTI-layout sequence");
  cmd->add_option("--poses", o->poses, "Ground-truth trajectory to drive (KITTI, TUM or EuRoC)");
  cmd->add_option("--times", o->times, "KITTI times.txt for --poses (default: i / fps)");
  cmd->add_option("--calib", o->calib, "KITTI calib.txt: camera intrinsics from P0");
  cmd->add_option("--format", o->format, "Trajectory format: auto, kitti, tum, euroc")
      ->capture_default_str();
  cmd->add_option("--shape", o->shape, "Built-in trajectory: loop, eight or reverse");
  cmd->add_option("--laps", o->shape_settings.laps, "Times around for loop and eight")
      ->capture_default_str();
  cmd->add_option("--fps", o->shape_settings.fps, "Frame rate of shapes and untimed KITTI poses")
      ->capture_default_str();
  cmd->add_option("--speed", o->shape_settings.speed, "Speed along a shape, m/s")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder (gets sequences/NN and poses/NN.txt)")
      ->required();
  cmd->add_option("--sequence", o->sequence, "Sequence name NN (default: from --poses, else 00)");
  cmd->add_option("--frames", o->frames, "Render only the first N frames (0: all)");
  cmd->add_option("--only", o->only,
                  "Render only these frame indices, for previews (poses and times stay whole)")
      ->delimiter(',');
  cmd->add_option("--seed", o->sim.seed, "Seed of the city, textures, vehicles and noise")
      ->capture_default_str();
  cmd->add_option("--scale", o->scale, "Image scale of the full-resolution camera")
      ->capture_default_str();
  cmd->add_option("--width", o->width, "Full-resolution image width (default: KITTI's)");
  cmd->add_option("--height", o->height, "Full-resolution image height");
  cmd->add_option("--fx", o->fx, "Full-resolution focal length x, pixels");
  cmd->add_option("--fy", o->fy, "Full-resolution focal length y, pixels");
  cmd->add_option("--cx", o->cx, "Full-resolution principal point x, pixels");
  cmd->add_option("--cy", o->cy, "Full-resolution principal point y, pixels");
  cmd->add_option("--k1", o->k1, "Radial distortion k1 (radial-tangential model)");
  cmd->add_option("--k2", o->k2, "Radial distortion k2");
  cmd->add_option("--threads", o->sim.threads, "Rendering threads")->capture_default_str();
  cmd->add_option("--lateral-offset", o->sim.lateral_offset,
                  "Drive this many metres to the right while revisiting a place")
      ->capture_default_str();
  cmd->add_flag("--no-vehicles", o->no_vehicles, "No parked or oncoming cars");
  cmd->add_option("--photos", o->photos, "Folder of photos used as extra poster textures");
  cmd->add_option("--noise", o->sim.appearance.noise_sigma, "Sensor noise sigma, gray levels")
      ->capture_default_str();
  cmd->add_option("--exposure", o->sim.appearance.exposure_amplitude,
                  "Peak relative exposure drift")
      ->capture_default_str();
  cmd->add_option("--vignetting", o->sim.appearance.vignetting, "Corner darkening, fraction")
      ->capture_default_str();
  cmd->add_option("--blur", o->sim.appearance.blur_sigma, "Lens blur sigma, pixels")
      ->capture_default_str();
  cmd->add_flag("--check", o->check,
                "After writing, print ORB F-RANSAC inliers of consecutive, revisit and unrelated "
                "frame pairs");
  cmd->add_flag("--check-clearance", o->check_clearance,
                "Render nothing: print the frames whose camera is too close to ground of another "
                "level, or not at a sane height above its road");
  cmd->add_option("--check-pairs", o->check_settings.pairs, "Pairs of each kind for --check")
      ->capture_default_str();
  cmd->callback([o] { RunSim(*o); });
}

}  // namespace hgi::apps
