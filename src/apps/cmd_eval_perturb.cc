// `hgi_slam eval perturb`: a drifting estimate made from ground truth, for trying ATE/RPE and
// for the reproducible figures in docs/EVALUATION.md.

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/eval_commands.h"
#include "hgi/eval/perturbation.h"
#include "hgi/util/error.h"

namespace hgi::apps {

namespace {

struct PerturbInputs {
  std::string input_path, output_path;
  std::string format = "auto", output_format = "tum", times_path;
  eval::PerturbationOptions options;
  double frame_scale = 1.0, frame_rotation_deg = 0.0;
  std::string frame_axis = "y";
  std::vector<double> frame_translation = {0, 0, 0};
};

Eigen::Vector3d Axis(const std::string& name) {
  if (name == "x") return Eigen::Vector3d::UnitX();
  if (name == "y") return Eigen::Vector3d::UnitY();
  if (name == "z") return Eigen::Vector3d::UnitZ();
  throw InputError("", "unknown axis '" + name + "' (expected x, y or z)");
}

void RunPerturb(const PerturbInputs& in) {
  io::Trajectory gt = io::ReadTrajectory(in.input_path, io::ParseTrajectoryFormat(in.format));
  if (!in.times_path.empty()) io::AttachTimes(&gt, io::ReadTimes(in.times_path), in.times_path);
  const io::TrajectoryFormat out_format = io::ParseTrajectoryFormat(in.output_format);
  if (!(in.frame_scale > 0)) throw InputError("", "--frame-scale must be positive");
  eval::PerturbationOptions options = in.options;
  options.frame = geometry::Sim3(
      Eigen::Quaterniond(
          Eigen::AngleAxisd(in.frame_rotation_deg * M_PI / 180, Axis(in.frame_axis))),
      Eigen::Vector3d(in.frame_translation[0], in.frame_translation[1], in.frame_translation[2]),
      in.frame_scale);
  const io::Trajectory out = eval::PerturbTrajectory(gt, options);
  io::WriteTrajectory(in.output_path, out, out_format);
  std::cout << "wrote " << out.size() << " poses to " << in.output_path << '\n';
}

}  // namespace

void RegisterEvalPerturbCommand(CLI::App& eval) {
  auto in = std::make_shared<PerturbInputs>();
  CLI::App* cmd = eval.add_subcommand("perturb", "Make a drifting estimate from ground truth");
  cmd->add_option("ground_truth", in->input_path, "Ground-truth trajectory")->required();
  cmd->add_option("output", in->output_path, "Where to write the perturbed trajectory")->required();
  cmd->add_option("--format", in->format, "Input format: auto, kitti, tum or euroc")
      ->capture_default_str();
  cmd->add_option("--times", in->times_path, "times.txt for a KITTI ground truth");
  cmd->add_option("--out-format", in->output_format, "tum, kitti or euroc")->capture_default_str();
  cmd->add_option("--seed", in->options.seed, "Random seed")->capture_default_str();
  cmd->add_option("--trans-noise", in->options.translation_noise,
                  "Step translation noise, fraction of the step length")
      ->capture_default_str();
  cmd->add_option("--rot-noise-deg", in->options.rotation_noise_deg,
                  "Rotation noise per frame and axis, degrees")
      ->capture_default_str();
  cmd->add_option("--scale-drift", in->options.scale_drift_per_100m,
                  "Relative scale change per 100 m")
      ->capture_default_str();
  cmd->add_option("--frame-scale", in->frame_scale, "Scale of the output frame")
      ->capture_default_str();
  cmd->add_option("--frame-rotation-deg", in->frame_rotation_deg, "Rotation of the output frame")
      ->capture_default_str();
  cmd->add_option("--frame-axis", in->frame_axis, "Axis of that rotation: x, y or z")
      ->capture_default_str();
  cmd->add_option("--frame-translation", in->frame_translation, "Translation of the output frame")
      ->expected(3);
  cmd->callback([in] { RunPerturb(*in); });
}

}  // namespace hgi::apps
