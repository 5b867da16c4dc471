#include "hgi/loop/loop_detector.h"

#include "hgi/util/error.h"

namespace hgi::loop {

LoopMode ParseLoopMode(const std::string& name) {
  if (name == "orb") return LoopMode::kOrb;
  if (name == "geometric") return LoopMode::kGeometric;
  if (name == "salient") return LoopMode::kSalient;
  if (name == "hgi") return LoopMode::kHgi;
  throw InputError("", "unknown loop mode '" + name + "' (orb, geometric, salient or hgi)");
}

std::string ToString(LoopMode mode) {
  switch (mode) {
    case LoopMode::kOrb: return "orb";
    case LoopMode::kGeometric: return "geometric";
    case LoopMode::kSalient: return "salient";
    case LoopMode::kHgi: return "hgi";
  }
  return "unknown";
}

}  // namespace hgi::loop
