#include "hgi/loop/loop_words.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "hgi/bow/checksum.h"
#include "hgi/bow/vocabulary_io.h"
#include "hgi/loop/verification_set.h"
#include "hgi/util/error.h"

namespace fs = std::filesystem;

namespace hgi::loop {

namespace {

std::string PickFile(const std::string& folder, const std::string& file, const std::string& name) {
  if (!file.empty()) return file;
  const fs::path path = fs::path(folder) / name;
  if (!fs::exists(path))
    throw InputError(path.string(),
                     "vocabulary not found (train the defaults with scripts/train_vocabularies.sh, "
                     "or name the file)");
  return path.string();
}

}  // namespace

LoopVocabularies LoadLoopVocabularies(const std::string& folder, const std::string& geometric_backend,
                                      const std::string& orb_file, const std::string& geometric_file,
                                      const std::string& salient_file) {
  LoopVocabularies v;
  const bool sift = geometric_backend == "sift";
  const std::string orb = PickFile(folder, orb_file, "orb.hgivoc");
  const std::string geometric =
      PickFile(folder, geometric_file, sift ? "sift.hgivoc" : "superpoint.hgivoc");
  const std::string salient = PickFile(folder, salient_file, "salient.hgivoc");
  v.orb = std::make_shared<bow::OrbVocabulary>(bow::LoadVocabulary<bow::BinaryDescriptor256>(orb));
  if (sift)
    v.geometric = std::make_shared<GeometricVocabulary>(
        bow::LoadVocabulary<bow::FloatDescriptor128>(geometric));
  else
    v.geometric = std::make_shared<GeometricVocabulary>(
        bow::LoadVocabulary<bow::FloatDescriptor256>(geometric));
  v.salient =
      std::make_shared<bow::SalientVocabulary>(bow::LoadVocabulary<bow::ByteDescriptor128>(salient));
  v.description = "orb " + orb + ", geometric " + geometric + ", salient " + salient;
  v.files = {orb, geometric, salient};
  return v;
}

LoopWordsExtractor::LoopWordsExtractor(feature::HgiFeatureExtractor features,
                                       const feature::OrbSettings& orb,
                                       LoopVocabularies vocabularies,
                                       bool keep_features, bool orb_words, bool orb_features)
    : features_(std::move(features)),
      orb_(orb),
      vocabularies_(std::move(vocabularies)),
      keep_features_(keep_features),
      orb_words_(orb_words),
      orb_features_(orb_features) {}

std::optional<LoopWordsRecord> LoopWordsExtractor::addFrame(std::size_t index, const cv::Mat& gray) {
  std::optional<feature::HgiFrame> h = features_.addFrame(index, gray);
  const cv::Mat centre = previous_gray_;
  const std::size_t centre_index = previous_index_;
  previous_gray_ = gray;
  previous_index_ = index;
  if (!h) return std::nullopt;
  if (h->frame != centre_index) throw std::logic_error("LoopWordsExtractor: triple out of order");
  LoopWordsRecord r;
  r.words.frame = h->frame;
  r.times = h->times;
  feature::OrbFeatures orb;
  if (orb_words_ || (keep_features_ && orb_features_)) {
    ScopedStage stage(&r.times, "orb_features");
    orb = orb_.extract(centre);
  }
  if (orb_words_) {
    ScopedStage stage(&r.times, "bow_orb");
    r.words.orb = vocabularies_.orb->transform(orb.descriptors);
  }
  {
    ScopedStage stage(&r.times, "bow_geometric");
    const cv::Mat& d = h->geometric.features.descriptors;
    if (!d.empty())
      r.words.geometric = std::visit([&](const auto& v) { return v.transform(d); }, *vocabularies_.geometric);
  }
  {
    ScopedStage stage(&r.times, "bow_salient");
    if (!h->salient.descriptors.empty())
      r.words.salient = vocabularies_.salient->transform(h->salient.descriptors);
  }
  if (keep_features_) {
    r.words.features = ToVerificationFeatures(h->geometric.features);
  }
  if (keep_features_ && !orb.keypoints.empty()) {
    // Strongest first (FAST response), so that verification can use the first N.
    std::vector<int> order(orb.keypoints.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return orb.keypoints[static_cast<std::size_t>(a)].response >
             orb.keypoints[static_cast<std::size_t>(b)].response;
    });
    r.words.orb_features.descriptors.create(static_cast<int>(order.size()), orb.descriptors.cols,
                                            orb.descriptors.type());
    for (std::size_t i = 0; i < order.size(); ++i) {
      r.words.orb_features.points.push_back(orb.keypoints[static_cast<std::size_t>(order[i])].pt);
      orb.descriptors.row(order[i]).copyTo(r.words.orb_features.descriptors.row(static_cast<int>(i)));
    }
  }
  return r;
}

// ---- cache file ----

namespace {

constexpr char kMagic[8] = {'H', 'G', 'I', 'L', 'O', 'O', 'P', 'W'};
constexpr std::uint32_t kVersion = 4;  // 2: verification features, 3-4: ORB ones, strongest first

template <typename T>
void Put(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

void PutString(std::string* out, const std::string& s) {
  Put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out->append(s);
}

void PutBow(std::string* out, const bow::BowVector& v) {
  Put<std::uint32_t>(out, static_cast<std::uint32_t>(v.size()));
  for (const auto& e : v) {
    Put<std::uint32_t>(out, e.word);
    Put<double>(out, e.weight);
  }
}

void PutFeatures(std::string* out, const VerificationFeatures& f) {
  Put<std::uint32_t>(out, static_cast<std::uint32_t>(f.points.size()));
  for (const auto& p : f.points) {
    Put<float>(out, p.x);
    Put<float>(out, p.y);
  }
  const auto cols = static_cast<std::uint32_t>(f.descriptors.empty() ? 0 : f.descriptors.cols);
  // Float (geometric set) or byte (ORB) rows.
  const bool binary = !f.descriptors.empty() && f.descriptors.type() == CV_8U;
  if (!f.descriptors.empty() && !binary && f.descriptors.type() != CV_32F)
    throw std::logic_error("loop-words file: descriptors must be CV_32F or CV_8U");
  Put<std::uint8_t>(out, binary ? 1 : 0);
  Put<std::uint32_t>(out, cols);
  const std::size_t row_bytes = cols * (binary ? 1 : sizeof(float));
  for (int r = 0; r < f.descriptors.rows; ++r) out->append(f.descriptors.ptr<char>(r), row_bytes);
}

class Reader {
 public:
  Reader(const std::string& path, const std::string& data, std::size_t end)
      : path_(path), data_(data), end_(end) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  void getBytes(char* to, std::size_t n) {
    need(n);
    std::memcpy(to, data_.data() + pos_, n);
    pos_ += n;
  }
  std::string getString() {
    const auto n = get<std::uint32_t>();
    need(n);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bow::BowVector getBow() {
    const auto n = get<std::uint32_t>();
    std::vector<bow::WordWeight> items(n);
    for (auto& item : items) {
      item.word = get<std::uint32_t>();
      item.weight = get<double>();
    }
    return bow::BowVector::FromSorted(std::move(items));
  }
  VerificationFeatures getFeatures() {
    VerificationFeatures f;
    const auto n = get<std::uint32_t>();
    f.points.resize(n);
    for (auto& p : f.points) {
      p.x = get<float>();
      p.y = get<float>();
    }
    const bool binary = get<std::uint8_t>() != 0;
    const auto cols = get<std::uint32_t>();
    if (n > 0 && cols > 0) {
      f.descriptors.create(static_cast<int>(n), static_cast<int>(cols), binary ? CV_8U : CV_32F);
      const std::size_t row_bytes = cols * (binary ? 1 : sizeof(float));
      for (std::uint32_t r = 0; r < n; ++r) getBytes(f.descriptors.ptr<char>(static_cast<int>(r)), row_bytes);
    }
    return f;
  }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > end_) throw InputError(path_, "truncated loop-words file");
  }
  const std::string& path_;
  const std::string& data_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

}  // namespace

void WriteLoopWordsFile(const std::string& path, const std::string& key,
                        const std::vector<LoopWordsRecord>& records) {
  std::string out(kMagic, sizeof(kMagic));
  Put<std::uint32_t>(&out, kVersion);
  PutString(&out, key);
  Put<std::uint64_t>(&out, records.size());
  for (const auto& r : records) {
    Put<std::uint64_t>(&out, r.words.frame);
    PutBow(&out, r.words.orb);
    PutBow(&out, r.words.geometric);
    PutBow(&out, r.words.salient);
    PutFeatures(&out, r.words.features);
    PutFeatures(&out, r.words.orb_features);
    Put<std::uint32_t>(&out, static_cast<std::uint32_t>(r.times.stages().size()));
    for (const auto& [stage, ms] : r.times.stages()) {
      PutString(&out, stage);
      Put<double>(&out, ms);
    }
  }
  Put<std::uint64_t>(&out, bow::Checksum64(out.data(), out.size()));
  std::ofstream file(path, std::ios::binary);
  file.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!file) throw InputError(path, "cannot write loop-words file");
}

std::optional<std::vector<LoopWordsRecord>> ReadLoopWordsFile(const std::string& path,
                                                              const std::string& key) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return std::nullopt;
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string data = buffer.str();
  if (data.size() < sizeof(kMagic) + 12 || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0)
    throw InputError(path, "not a loop-words file");
  const std::size_t end = data.size() - sizeof(std::uint64_t);
  std::uint64_t stored_checksum;
  std::memcpy(&stored_checksum, data.data() + end, sizeof(stored_checksum));
  if (stored_checksum != bow::Checksum64(data.data(), end))
    throw InputError(path, "corrupt loop-words file (checksum mismatch)");
  Reader in(path, data, end);
  for (std::size_t i = 0; i < sizeof(kMagic); ++i) in.get<char>();
  if (in.get<std::uint32_t>() != kVersion) return std::nullopt;
  if (in.getString() != key) return std::nullopt;
  const auto count = in.get<std::uint64_t>();
  std::vector<LoopWordsRecord> records(count);
  for (auto& r : records) {
    r.words.frame = in.get<std::uint64_t>();
    r.words.orb = in.getBow();
    r.words.geometric = in.getBow();
    r.words.salient = in.getBow();
    r.words.features = in.getFeatures();
    r.words.orb_features = in.getFeatures();
    const auto stages = in.get<std::uint32_t>();
    for (std::uint32_t s = 0; s < stages; ++s) {
      const std::string name = in.getString();
      r.times.add(name, in.get<double>());
    }
  }
  return records;
}

}  // namespace hgi::loop
