#include "hgi/bow/training_set.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <numeric>
#include <random>

#include <opencv2/imgcodecs.hpp>

#include "hgi/bow/descriptor_files.h"
#include "hgi/bow/synthetic_scenes.h"
#include "hgi/bow/training_features.h"
#include "hgi/io/frame_source.h"
#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::bow {

std::size_t DefaultMaxDescriptors(DescriptorType type) {
  switch (type) {
    case DescriptorType::kBinary256:
      return 4'000'000;  // 128 MB of 32-byte descriptors
    case DescriptorType::kFloat256:
      return 500'000;  // 512 MB of 1-KB descriptors
    case DescriptorType::kUint8x128:
      return 1'000'000;  // 128 MB of 128-byte descriptors
    case DescriptorType::kFloat128:
      return 1'000'000;  // 512 MB of 512-byte descriptors
  }
  return 0;
}

namespace {

// One training image.
struct Item {
  enum class Kind { kImageFile, kDescriptorFile, kSequenceFrame, kSyntheticScene };
  Kind kind;
  std::string path;
  std::shared_ptr<io::FrameSource> source;  // for sequence frames
  std::uint64_t index = 0;                  // the frame, or the synthetic scene's seed
};

bool IsImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif", ".tiff"})
    if (ext == e) return true;
  return false;
}

void AddSequence(const std::string& path, std::vector<Item>& items) {
  std::shared_ptr<io::FrameSource> source = io::OpenFrameSource(path);
  for (std::size_t i = 0; i < source->size(); ++i)
    items.push_back({Item::Kind::kSequenceFrame, path, source, i});
}

std::vector<Item> ExpandInputs(const std::vector<std::string>& inputs) {
  std::vector<Item> items;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<std::string> descriptor_files;
      for (const auto& e : fs::directory_iterator(input))
        if (e.is_regular_file() && IsDescriptorFile(e.path().string()))
          descriptor_files.push_back(e.path().string());
      std::sort(descriptor_files.begin(), descriptor_files.end());
      if (descriptor_files.empty()) AddSequence(input, items);
      for (const std::string& f : descriptor_files)
        items.push_back({Item::Kind::kDescriptorFile, f, nullptr, 0});
    } else if (!fs::exists(input, ec)) {
      throw InputError(input, "no such file or folder");
    } else if (IsDescriptorFile(input)) {
      items.push_back({Item::Kind::kDescriptorFile, input, nullptr, 0});
    } else if (IsImageFile(input)) {
      items.push_back({Item::Kind::kImageFile, input, nullptr, 0});
    } else {
      AddSequence(input, items);  // a video
    }
  }
  return items;
}

// The extractor is made on first use, so descriptor files alone need no model.
cv::Mat LoadDescriptors(const Item& item, const TrainingSetOptions& o, int features,
                        std::unique_ptr<TrainingExtractor>& extractor) {
  if (item.kind == Item::Kind::kDescriptorFile) {
    cv::Mat d = ReadDescriptorFile(item.path);
    const bool floats = IsFloatDescriptor(o.type);
    if (!d.empty() &&
        (d.type() != (floats ? CV_32FC1 : CV_8UC1) || d.cols != DescriptorLength(o.type)))
      throw InputError(item.path, "holds " + std::to_string(d.cols) + " columns of " +
                                      cv::typeToString(d.type()) + "; a " + ToString(o.type) +
                                      " vocabulary needs " +
                                      std::to_string(DescriptorLength(o.type)) +
                                      (floats ? " float32" : " uint8"));
    return d;
  }
  cv::Mat gray;
  if (item.kind == Item::Kind::kSyntheticScene) {
    gray = SyntheticScene(item.index);
  } else if (item.kind == Item::Kind::kSequenceFrame) {
    gray = item.source->read(static_cast<std::size_t>(item.index)).image;
  } else {
    gray = cv::imread(item.path, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw InputError(item.path, "cannot decode image");
  }
  if (!extractor) {
    feature::HgiFeatureSettings hgi;
    if (o.superpoint_width >= 0) hgi.superpoint.width = o.superpoint_width;
    hgi.validate("--width");
    extractor = std::make_unique<TrainingExtractor>(o.type, features, o.models, hgi);
  }
  return extractor->extract(gray);
}

// Keeps `keep` random rows (in their original order).
cv::Mat SubsampleRows(const cv::Mat& d, std::size_t keep, std::mt19937_64& rng) {
  if (static_cast<std::size_t>(d.rows) <= keep) return d;
  std::vector<int> rows(static_cast<std::size_t>(d.rows));
  std::iota(rows.begin(), rows.end(), 0);
  std::shuffle(rows.begin(), rows.end(), rng);
  rows.resize(keep);
  std::sort(rows.begin(), rows.end());
  cv::Mat out(static_cast<int>(keep), d.cols, d.type());
  for (std::size_t i = 0; i < keep; ++i) d.row(rows[i]).copyTo(out.row(static_cast<int>(i)));
  return out;
}

}  // namespace

TrainingSet CollectTrainingSet(const std::vector<std::string>& inputs,
                               const TrainingSetOptions& options, const CollectProgress& progress) {
  if (options.features_per_image < 0) throw InputError("", "--features-per-image must be positive");
  const int features = options.features_per_image > 0 ? options.features_per_image
                                                      : DefaultFeaturesPerImage(options.type);
  std::vector<Item> items = ExpandInputs(inputs);
  for (std::size_t i = 0; i < options.synthetic_scenes; ++i)
    items.push_back(
        {Item::Kind::kSyntheticScene, "synthetic scene", nullptr, kSyntheticTrainingSeed + i});
  TrainingSet set;
  set.images_found = items.size();
  if (items.empty()) throw InputError("", "no training images or descriptor files found");
  if (options.max_images > 0 && items.size() > options.max_images) {
    std::vector<Item> spaced;
    for (std::size_t i = 0; i < options.max_images; ++i)
      spaced.push_back(items[i * items.size() / options.max_images]);
    items = std::move(spaced);
  }
  const std::size_t budget =
      options.max_descriptors ? options.max_descriptors : DefaultMaxDescriptors(options.type);
  const std::size_t per_image_cap = static_cast<std::size_t>(features);
  const std::size_t quota =
      std::max<std::size_t>(1, std::min(per_image_cap, budget / items.size()));

  std::mt19937_64 rng(options.seed);
  std::unique_ptr<TrainingExtractor> extractor;
  bool any_images = false, any_files = false;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].kind == Item::Kind::kDescriptorFile)
      any_files = true;
    else
      any_images = true;
    cv::Mat d = LoadDescriptors(items[i], options, features, extractor);
    set.descriptors_extracted += static_cast<std::size_t>(d.rows);
    d = SubsampleRows(d, quota, rng);
    set.descriptors_kept += static_cast<std::size_t>(d.rows);
    set.images.push_back(d);
    if (progress) progress(i + 1, items.size());
  }
  const std::string extractor_name = extractor ? extractor->name() : "";
  set.source = any_images && any_files ? extractor_name + " and descriptor files"
               : any_images            ? extractor_name
                                       : "descriptor files";
  if (options.synthetic_scenes > 0)
    set.source += ", with " + std::to_string(options.synthetic_scenes) + " synthetic scenes";
  return set;
}

}  // namespace hgi::bow
