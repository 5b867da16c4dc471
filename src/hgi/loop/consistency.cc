#include "hgi/loop/consistency.h"

#include <cstdlib>

namespace hgi::loop {

bool ConsistencyFilter::update(long match) {
  if (match < 0) {
    if (++missed_ > settings_.max_misses) chain_ = 0;
    return false;
  }
  if (chain_ > 0 && std::labs(match - last_match_) <= settings_.max_frame_gap) {
    ++chain_;
  } else {
    chain_ = 1;
  }
  missed_ = 0;
  last_match_ = match;
  return chain_ >= settings_.queries;
}

}  // namespace hgi::loop
