// `hgi_slam vocab train|info|convert`: bag-of-words vocabularies for ORB, SuperPoint and
// salient descriptors, in our binary format or ORB-SLAM2's DBoW2 text format.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "hgi/bow/training.h"
#include "hgi/bow/training_set.h"
#include "hgi/bow/vocabulary_io.h"
#include "hgi/feature/hgi_features.h"
#include "hgi/util/error.h"
#include "hgi/util/progress.h"

namespace hgi::apps {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), s < 1 ? "%.3f s" : "%.1f s", s);
  return buf;
}

std::string Megabytes(const std::string& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f MB", ec ? 0.0 : double(bytes) / 1e6);
  return buf;
}

// Turns a bad option value (std::invalid_argument from a parser) into a one-line input error.
template <class Fn>
auto Checked(const std::string& option, Fn&& fn) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw InputError("", option + ": " + e.what());
  }
}

bow::VocabularyFormat ResolveFormat(const std::string& format, const std::string& path) {
  if (format.empty() || format == "auto") return bow::FormatForPath(path);
  if (format == "binary") return bow::VocabularyFormat::kBinary;
  if (format == "text" || format == "dbow2-text") return bow::VocabularyFormat::kDbow2Text;
  throw InputError("", "--format must be auto, binary or text, not '" + format + "'");
}

struct TrainOptions {
  std::string type;
  std::vector<std::string> inputs;
  std::string out;
  int branching = 0;  // 0: the type's default
  int depth = 0;
  std::size_t max_images = 0;
  int features_per_image = 0;  // 0: the type's default
  std::size_t max_descriptors = 0;
  std::string weighting = "tf-idf";
  std::string scoring = "l1";
  int iterations = bow::TrainingSettings{}.max_iterations;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string format = "auto";
  std::size_t synthetic = 0;
  feature::ModelOptions models;
  int width = -1;
};

template <class Traits>
bow::Vocabulary<Traits> Train(const bow::TrainingSet& set, const bow::TrainingSettings& settings) {
  std::unique_ptr<ProgressBar> bar;
  return bow::TrainVocabulary<Traits>(set.images, settings,
                                      [&](std::size_t done, std::size_t total) {
                                        if (!bar)
                                          bar = std::make_unique<ProgressBar>("k-means ", total);
                                        bar->update(done);
                                      });
}

void RunTrain(const TrainOptions& o) {
  const bow::DescriptorType type =
      Checked("--type", [&] { return bow::ParseDescriptorType(o.type); });
  bow::TrainingSettings settings = bow::DefaultTrainingSettings(type);
  if (o.branching > 0) settings.branching = o.branching;
  if (o.depth > 0) settings.depth = o.depth;
  settings.weighting = Checked("--weighting", [&] { return bow::ParseWeighting(o.weighting); });
  settings.scoring = Checked("--scoring", [&] { return bow::ParseScoring(o.scoring); });
  settings.max_iterations = o.iterations;
  settings.seed = o.seed;
  settings.threads = o.threads;
  Checked("-k/-L/--iterations", [&] { bow::CheckTrainingSettings(settings); });
  const bow::VocabularyFormat format = ResolveFormat(o.format, o.out);

  bow::TrainingSetOptions set_options;
  set_options.type = type;
  set_options.max_images = o.max_images;
  set_options.features_per_image = o.features_per_image;
  set_options.max_descriptors = o.max_descriptors;
  set_options.seed = o.seed;
  set_options.synthetic_scenes = o.synthetic;
  set_options.models = o.models;
  set_options.superpoint_width = o.width;
  if (o.inputs.empty() && o.synthetic == 0)
    throw InputError("", "vocab train needs input images or descriptor files, or --synthetic N");
  const auto start = Clock::now();
  bow::TrainingSet set;
  {
    std::unique_ptr<ProgressBar> bar;
    set = bow::CollectTrainingSet(o.inputs, set_options, [&](std::size_t done, std::size_t total) {
      if (!bar) bar = std::make_unique<ProgressBar>("features", total);
      bar->update(done);
    });
  }
  std::cout << "training set: " << set.images.size() << " images (of " << set.images_found
            << " found), " << set.descriptors_kept << " descriptors kept of "
            << set.descriptors_extracted << " from " << set.source << "\n";

  const auto train_start = Clock::now();
  bow::AnyVocabulary vocabulary = Checked("training", [&]() -> bow::AnyVocabulary {
    switch (type) {
      case bow::DescriptorType::kBinary256:
        return Train<bow::BinaryDescriptor256>(set, settings);
      case bow::DescriptorType::kFloat256:
        return Train<bow::FloatDescriptor256>(set, settings);
      case bow::DescriptorType::kUint8x128:
        return Train<bow::ByteDescriptor128>(set, settings);
      case bow::DescriptorType::kFloat128:
        return Train<bow::FloatDescriptor128>(set, settings);
    }
    throw std::invalid_argument("unknown type");
  });
  const std::string description = "trained by hgi_slam " HGI_VERSION " on " +
                                  std::to_string(set.images.size()) + " images, " +
                                  std::to_string(set.descriptors_kept) + " descriptors from " +
                                  set.source + ", seed " + std::to_string(o.seed);
  std::visit(
      [&](auto& v) {
        v.setDescription(description);
        std::cout << "trained " << o.type << " vocabulary: k " << v.branching() << ", L "
                  << v.depth() << ", " << v.numNodes() << " nodes, " << v.numWords() << " words in "
                  << Seconds(SecondsSince(train_start)) << " (" << Seconds(SecondsSince(start))
                  << " in all)\n";
      },
      vocabulary);
  bow::SaveAnyVocabulary(vocabulary, o.out, format);
  std::cout << "wrote " << o.out << " (" << bow::ToString(format) << ", " << Megabytes(o.out)
            << ")\n";
}

void RunInfo(const std::string& path, const std::string& json_path) {
  const auto start = Clock::now();
  const bow::VocabularyFileKind kind = bow::PeekVocabularyFile(path);
  const bow::AnyVocabulary vocabulary = bow::LoadAnyVocabulary(path);
  const double load_s = SecondsSince(start);
  nlohmann::json j;
  std::visit(
      [&](const auto& v) {
        j = {{"path", path},
             {"format", bow::ToString(kind.format)},
             {"type", bow::ToString(kind.type)},
             {"k", v.branching()},
             {"L", v.depth()},
             {"nodes", v.numNodes()},
             {"words", v.numWords()},
             {"weighting", bow::ToString(v.weighting())},
             {"scoring", bow::ToString(v.scoring())},
             {"description", v.description()},
             {"load_s", load_s}};
      },
      vocabulary);
  std::cout << "file:        " << path << " (" << Megabytes(path) << ")\n"
            << "format:      " << j["format"].get<std::string>() << "\n"
            << "type:        " << j["type"].get<std::string>() << "\n"
            << "k, L:        " << j["k"] << ", " << j["L"] << "\n"
            << "nodes:       " << j["nodes"] << "\n"
            << "words:       " << j["words"] << "\n"
            << "weighting:   " << j["weighting"].get<std::string>() << "\n"
            << "scoring:     " << j["scoring"].get<std::string>() << "\n"
            << "description: " << j["description"].get<std::string>() << "\n"
            << "load time:   " << Seconds(load_s) << "\n";
  if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
}

void RunConvert(const std::string& in, const std::string& out, const std::string& format_name) {
  const bow::VocabularyFormat format = ResolveFormat(format_name, out);
  const auto start = Clock::now();
  const bow::AnyVocabulary vocabulary = bow::LoadAnyVocabulary(in);
  const double load_s = SecondsSince(start);
  bow::SaveAnyVocabulary(vocabulary, out, format);
  std::cout << "read " << in << " (" << bow::ToString(bow::PeekVocabularyFile(in).format) << ", "
            << Seconds(load_s) << "), wrote " << out << " (" << bow::ToString(format) << ", "
            << Megabytes(out) << ")\n";
}

}  // namespace

void RegisterVocabCommand(CLI::App& app) {
  CLI::App* vocab =
      app.add_subcommand("vocab", "Bag-of-words vocabularies: train, inspect, convert");
  vocab->require_subcommand(1);

  auto train = std::make_shared<TrainOptions>();
  CLI::App* t =
      vocab->add_subcommand("train", "Train a vocabulary tree (hierarchical k-means++, tf-idf)");
  t->add_option("--type", train->type,
                "Descriptor type: orb, superpoint, salient, or sift (the geometric features' "
                "fallback without a SuperPoint model)")
      ->required();
  t->add_option(
      "inputs", train->inputs,
      "Images, sequence folders (KITTI, EuRoC, TUM, image folder), videos, or descriptor files "
      "(.npy, .yml[.gz], .xml[.gz]) and folders of them");
  t->add_option("--synthetic", train->synthetic,
                "Also train on this many generated textured scenes (no data needed)");
  t->add_option("--out", train->out, "Output vocabulary (.txt: DBoW2 text; otherwise binary)")
      ->required();
  t->add_option("-k,--branching", train->branching, "Branching factor (default 10)");
  t->add_option("-L,--depth", train->depth,
                "Depth levels (default: orb 6, salient 6, superpoint 5, sift 5)");
  t->add_option("--max-images", train->max_images,
                "Use at most this many images, evenly spaced (0: all)");
  t->add_option("--features-per-image", train->features_per_image,
                "Descriptors per image at most (default: orb 2000, others 1000)");
  t->add_option(
      "--max-descriptors", train->max_descriptors,
      "Descriptor budget; images are subsampled to fit (default: orb 4M, superpoint 500k, "
      "salient and sift 1M)");
  t->add_option("--models", train->models.models_dir,
                "Folder with the SuperPoint and saliency models (default: $HGI_MODELS)");
  t->add_option("--superpoint", train->models.superpoint_model, "SuperPoint ONNX file");
  t->add_option("--width", train->width, "SuperPoint working width (multiple of 8; default: 512)");
  t->add_option("--saliency", train->models.saliency_model, "Saliency ONNX file");
  t->add_option("--weighting", train->weighting, "tf-idf, tf, idf or binary")
      ->capture_default_str();
  t->add_option("--scoring", train->scoring, "l1, l2 or cosine")->capture_default_str();
  t->add_option("--iterations", train->iterations, "Lloyd iterations per node at most")
      ->capture_default_str();
  t->add_option("--seed", train->seed, "Random seed")->capture_default_str();
  t->add_option("--threads", train->threads, "Training threads (0: all cores)")
      ->capture_default_str();
  t->add_option("--format", train->format, "auto (by extension), binary or text")
      ->capture_default_str();
  t->callback([train] { RunTrain(*train); });

  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<std::string>();
  CLI::App* i =
      vocab->add_subcommand("info", "Show a vocabulary's type, k, L, words, weighting and scoring");
  i->add_option("file", *info_path, "Vocabulary file (binary or DBoW2 text)")->required();
  i->add_option("--json", *info_json, "Also write the summary as JSON");
  i->callback([info_path, info_json] { RunInfo(*info_path, *info_json); });

  auto convert_in = std::make_shared<std::string>();
  auto convert_out = std::make_shared<std::string>();
  auto convert_format = std::make_shared<std::string>("auto");
  CLI::App* c = vocab->add_subcommand(
      "convert", "Convert between the binary and DBoW2 text (ORBvoc.txt) formats");
  c->add_option("in", *convert_in, "Input vocabulary (either format)")->required();
  c->add_option("out", *convert_out, "Output vocabulary (.txt: DBoW2 text; otherwise binary)")
      ->required();
  c->add_option("--format", *convert_format, "auto (by extension), binary or text")
      ->capture_default_str();
  c->callback([convert_in, convert_out, convert_format] {
    RunConvert(*convert_in, *convert_out, *convert_format);
  });
}

}  // namespace hgi::apps
