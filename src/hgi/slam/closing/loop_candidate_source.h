#pragma once
// Where loop candidates come from: a keyframe goes in, keyframes that may show the same place
// come out, each with the source's score. The ORB bag-of-words detector is one source; the
// HGI detector hands its candidates in through the same interface. Verification (Sim(3) on
// ORB matches) is the same for every source.

#include <memory>
#include <string>
#include <vector>

namespace hgi::slam {

class KeyFrame;

struct LoopCandidate {
  std::shared_ptr<KeyFrame> keyframe;
  double score = 0;
  std::string source = "orb";  ///< which source produced it (written with an accepted loop)
};

class LoopCandidateSource {
 public:
  virtual ~LoopCandidateSource() = default;
  virtual std::string name() const = 0;
  /// Called once for every new keyframe, in order (it is in the place database already).
  /// Candidates must not include the keyframe itself nor its covisible neighbours.
  virtual std::vector<LoopCandidate> candidates(const std::shared_ptr<KeyFrame>& keyframe) = 0;
  /// A keyframe skipped by loop closing (too soon after the last loop): no query, but a source
  /// with temporal state may want to know.
  virtual void skipped(const std::shared_ptr<KeyFrame>& keyframe) { (void)keyframe; }
  /// The map was reset: forget every keyframe seen so far (ids start again at 0).
  virtual void reset() {}
};

}  // namespace hgi::slam
