#include "hgi/feature/triple_merge.h"

#include <array>
#include <limits>
#include <queue>
#include <tuple>

namespace hgi::feature {

namespace {

// Below every cosine similarity: "no other-frame descriptor left".
constexpr float kNoPartner = -std::numeric_limits<float>::infinity();

struct Entry {
  float redundancy;
  bool from_neighbour;  // true sorts first on equal redundancy
  int index;
  bool operator<(const Entry& o) const {
    // std::priority_queue pops the largest: highest redundancy, then neighbour frames, then
    // the lowest index (a fixed order, for reproducible output).
    return std::tie(redundancy, from_neighbour, o.index) <
           std::tie(o.redundancy, o.from_neighbour, index);
  }
};

}  // namespace

MergedFeatures TripleMerge(const GeometricFeatures& previous, const GeometricFeatures& centre,
                           const GeometricFeatures& next, std::size_t target_count) {
  const std::array<const GeometricFeatures*, 3> frames = {&previous, &centre, &next};
  MergedFeatures all;
  std::array<int, 4> offsets{};
  int cols = 0;
  for (const auto* f : frames) cols = std::max(cols, f->descriptors.cols);
  for (int k = 0; k < 3; ++k) {
    const GeometricFeatures& f = *frames[k];
    CV_Assert(f.empty() || (f.descriptors.type() == CV_32F && f.descriptors.cols == cols &&
                            f.descriptors.rows == static_cast<int>(f.size())));
    offsets[k + 1] = offsets[k] + static_cast<int>(f.size());
    all.features.keypoints.insert(all.features.keypoints.end(), f.keypoints.begin(),
                                  f.keypoints.end());
    all.source.insert(all.source.end(), f.size(), static_cast<TripleSource>(k));
    if (!f.empty()) all.features.descriptors.push_back(f.descriptors);
  }
  const int n = offsets[3];
  if (all.features.descriptors.empty()) all.features.descriptors.create(0, cols, CV_32F);
  if (static_cast<std::size_t>(n) <= target_count) return all;

  cv::Mat unit = all.features.descriptors.clone();
  NormalizeRowsL2(unit);
  // Cosine similarities between frames only; same-frame pairs never make a feature redundant.
  cv::Mat similarity(n, n, CV_32F, cv::Scalar(kNoPartner));
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const cv::Range ra(offsets[a], offsets[a + 1]), rb(offsets[b], offsets[b + 1]);
      if (ra.size() == 0 || rb.size() == 0) continue;
      cv::Mat block = similarity(ra, rb);
      cv::gemm(unit.rowRange(ra), unit.rowRange(rb), 1.0, cv::noArray(), 0.0, block, cv::GEMM_2_T);
      cv::Mat mirror = similarity(rb, ra);
      cv::transpose(block, mirror);
    }
  }

  std::vector<char> alive(static_cast<std::size_t>(n), 1);
  // Highest and next-highest similarity of i to the kept descriptors of other frames, leaving
  // out `except`; `partner` is where the highest is.
  struct Redundancy {
    float highest = kNoPartner, next = kNoPartner;
    int partner = -1;
  };
  const auto measure = [&](int i, int except) {
    Redundancy r;
    const float* row = similarity.ptr<float>(i);
    for (int j = 0; j < n; ++j) {
      if (!alive[j] || j == except) continue;
      if (row[j] > r.highest) {
        r.next = r.highest;
        r.highest = row[j];
        r.partner = j;
      } else if (row[j] > r.next) {
        r.next = row[j];
      }
    }
    return r;
  };
  const auto entry = [&](int i, float redundancy) {
    return Entry{redundancy, all.source[i] != TripleSource::kCentre, i};
  };
  std::priority_queue<Entry> queue;
  for (int i = 0; i < n; ++i) queue.push(entry(i, measure(i, -1).highest));

  // Redundancies only fall as features are removed, so a popped entry whose value is still
  // current is the true maximum (lazy deletion).
  int remaining = n;
  while (remaining > static_cast<int>(target_count) && !queue.empty()) {
    const Entry top = queue.top();
    queue.pop();
    if (!alive[top.index]) continue;
    const Redundancy now = measure(top.index, -1);
    if (now.highest < top.redundancy) {
      queue.push(entry(top.index, now.highest));
      continue;
    }
    // The maximum belongs to a pair (top, partner) and one of the two goes: the one that stays
    // more redundant without the other (higher next similarity); on a tie the queue's order
    // decides (a neighbour frame's descriptor first).
    int removed = top.index;
    if (now.partner >= 0 && measure(now.partner, top.index).highest > now.next) {
      removed = now.partner;
      queue.push(entry(top.index, now.highest));  // stays; its value is refreshed when popped
    }
    alive[removed] = 0;
    --remaining;
  }

  std::vector<int> kept;
  for (int i = 0; i < n; ++i)
    if (alive[i]) kept.push_back(i);
  MergedFeatures out;
  out.features = all.features.select(kept);
  for (int i : kept) out.source.push_back(all.source[i]);
  return out;
}

}  // namespace hgi::feature
