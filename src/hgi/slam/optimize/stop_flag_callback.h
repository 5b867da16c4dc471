#pragma once
// Stops a Ceres solve between iterations when another thread raises a flag (ORB-SLAM2's
// mbAbortBA / mbStopGBA). What the stop means is the caller's: local BA keeps the iterate it
// reached (terminate successfully), an interrupted global BA discards its result (abort).

#include <atomic>

#include <ceres/iteration_callback.h>

namespace hgi::slam {

class StopFlagCallback : public ceres::IterationCallback {
 public:
  StopFlagCallback(const std::atomic<bool>* flag, ceres::CallbackReturnType when_raised)
      : flag_(flag), when_raised_(when_raised) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return flag_ && flag_->load() ? when_raised_ : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* flag_;
  ceres::CallbackReturnType when_raised_;
};

}  // namespace hgi::slam
