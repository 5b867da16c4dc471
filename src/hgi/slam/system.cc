#include "hgi/slam/system.h"

#include <mutex>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "hgi/slam/closing/loop_closing.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/hgi/hgi_loop_source.h"
#include "hgi/slam/hgi/hgi_loop_thread.h"
#include "hgi/slam/mapping/local_mapping.h"
#include "hgi/slam/place/descriptor_place_recognizer.h"

namespace hgi::slam {

System::System(const geometry::PinholeCamera& camera, const SlamSettings& slam_settings,
               SystemOptions options, std::unique_ptr<PlaceRecognizer> place,
               std::unique_ptr<LoopCandidateSource> loop_source, std::unique_ptr<HgiLoopThread> hgi)
    : options_(options),
      place_(std::move(place)),
      map_(std::make_unique<Map>()),
      hgi_(std::move(hgi)) {
  upsample_ = slam_settings.upsampleFor(camera);
  SlamSettings settings =
      upsample_ > 1 ? slam_settings.withSearchRadiiScaled(upsample_) : slam_settings;
  settings.tracking.live = settings.mapping.live = options.live && !options.sequential;
  if (!place_)
    place_ = std::make_unique<DescriptorPlaceRecognizer>(settings.place, settings.matcher);
  PlaceRecognizer* database = place_.get();
  map_->setKeyFrameErasedListener(
      [database](const std::shared_ptr<KeyFrame>& kf) { database->erase(kf); });
  mapping_ = std::make_unique<LocalMapping>(settings.mapping, settings.matcher,
                                            settings.bundle_adjustment, *map_, *place_);
  tracking_ = std::make_unique<Tracking>(upsample_ > 1 ? camera.scaled(upsample_) : camera,
                                         settings, *map_, *place_, *mapping_);
  if (hgi_) {
    if (!loop_source)
      throw std::invalid_argument(
          "System: an HGI thread needs the ORB loop source as its fallback");
    auto source = std::make_unique<HgiLoopSource>(hgi_->results(), *map_, std::move(loop_source),
                                                  settings.hgi.source);
    hgi_source_ = source.get();
    loop_source = std::move(source);
    if (!options_.sequential) hgi_->startThread();
  }
  if (loop_source) {
    loop_closing_ = std::make_unique<LoopClosing>(settings.loop_closing, settings.matcher,
                                                  settings.bundle_adjustment, *map_, *place_,
                                                  *mapping_, std::move(loop_source));
    LoopClosing* closing = loop_closing_.get();
    mapping_->setKeyFrameListener(
        [closing](const std::shared_ptr<KeyFrame>& kf) { closing->insertKeyFrame(kf); });
    tracking_->setMapResetListener([closing] { closing->reset(); });
    if (!options_.sequential) loop_closing_->startThread();
  }
  if (!options_.sequential) mapping_->startThread();
}

System::~System() {
  shutdown();
  map_->clear();
  place_->clear();
}

FrameRecord System::track(const cv::Mat& gray, double timestamp) {
  // The HGI thread gets the frame first, so that it works while tracking does.
  if (hgi_) hgi_->addFrame(frames_, timestamp, gray);
  ++frames_;
  FrameRecord record;
  if (upsample_ > 1) {
    // A new buffer per frame: tracking may keep a (shallow) reference to the image.
    cv::Mat upsampled;
    // The factor itself (not the rounded size ratio) maps pixel centres, as camera.scaled() does.
    cv::resize(gray, upsampled, cv::Size(), upsample_, upsample_, cv::INTER_LINEAR);
    record = tracking_->track(upsampled, timestamp);
  } else {
    record = tracking_->track(gray, timestamp);
  }
  if (options_.sequential) {
    if (hgi_) hgi_->processQueued();
    mapping_->processQueued();
    if (loop_closing_) loop_closing_->processQueued();
  }
  return record;
}

void System::shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  mapping_->stopThread();
  mapping_->processQueued();
  // Loop closing's last keyframes see every HGI result.
  if (hgi_) hgi_->stopThread();
  if (loop_closing_) {
    loop_closing_->stopThread();
    loop_closing_->processQueued();
  }
}

std::vector<TrajectoryPoint> System::frameTrajectory() const {
  std::lock_guard lock(map_->update_mutex);
  std::vector<TrajectoryPoint> out;
  for (const RelativePose& r : tracking_->relativePoses()) {
    if (!r.reference) continue;
    // A culled reference keyframe is reached through its spanning-tree parents.
    const auto T_rw = map_->keyFramePose(*r.reference);
    if (!T_rw) continue;
    const geometry::SE3 T_cw = r.T_cr * *T_rw;
    out.push_back({r.frame_id, r.timestamp, T_cw.inverse(), r.lost});
  }
  return out;
}

std::vector<TrajectoryPoint> System::keyFrameTrajectory() const {
  std::lock_guard lock(map_->update_mutex);
  std::vector<TrajectoryPoint> out;
  for (const auto& kf : map_->keyFrames()) {
    if (kf->isBad()) continue;
    out.push_back({kf->frame_id, kf->timestamp, kf->inversePose(), false});
  }
  return out;
}

}  // namespace hgi::slam
