#include "hgi/loop/consistency.h"

#include <cstdlib>

namespace hgi::loop {

bool ConsistencyFilter::update(long match) {
  if (match < 0) {
    chain_ = 0;
  } else if (chain_ > 0 && std::labs(match - last_match_) <= settings_.max_frame_gap) {
    ++chain_;
  } else {
    chain_ = 1;
  }
  last_match_ = match;
  return chain_ >= settings_.queries;
}

}  // namespace hgi::loop
