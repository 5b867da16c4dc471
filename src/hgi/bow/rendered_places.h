#pragma once
// Place recognition on the rendered city, for the bow tests and benchmarks (header only, so
// the library does not carry it). Training frames come from other trajectories and worlds
// (those scripts/train_vocabularies.sh renders: figure eights and an out-and-back route, world
// seeds 1001-1003); places from the first lap of a two-lap loop around a block (seed 1), and
// queries from its second lap: the same streets seen again with other parked cars, another
// exposure and noise, a few frames off the stored ones.

#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "hgi/bow/database.h"
#include "hgi/bow/training_features.h"
#include "hgi/bow/vocabulary.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"

namespace hgi::bow::testing {

struct TrainingRender {
  sim::Shape shape;
  std::uint64_t seed;
};

struct RenderedPlacesOptions {
  double scale = 0.5;  ///< of the KITTI camera: 621 x 188
  /// The training renders of scripts/train_vocabularies.sh, or the first few of them.
  std::vector<TrainingRender> training = {
      {sim::Shape::kEight, 1001}, {sim::Shape::kReverse, 1002}, {sim::Shape::kEight, 1003}};
  int training_step = 10;         ///< every this many frames of the training renders
  int place_step = 10;            ///< every this many frames of lap 1 is a place (8 m)
  int query_shift = 3;            ///< queries: lap 2, this many frames past a place
  std::uint64_t places_seed = 1;  ///< the loop's world
  int facade_max_size = 256;      ///< smaller textures build the world faster
  double lateral_offset = 0;      ///< metres to the right on the second lap
};

struct RenderedPlaces {
  std::vector<cv::Mat> training, places, queries;
  std::vector<Eigen::Vector3d> place_positions, query_positions;
};

inline std::vector<cv::Mat> RenderFrames(const sim::Simulator& sim,
                                         const std::vector<std::size_t>& frames) {
  auto context = sim.makeContext();
  std::vector<cv::Mat> out;
  for (std::size_t f : frames) out.push_back(sim.render(f, context.get()));
  return out;
}

inline RenderedPlaces RenderPlaces(const RenderedPlacesOptions& o = {}) {
  const geometry::PinholeCamera camera = sim::KittiDefaultCamera().scaled(o.scale);
  sim::SimSettings settings;
  settings.textures.facade_max_size = o.facade_max_size;
  RenderedPlaces r;
  for (const TrainingRender& t : o.training) {
    sim::ShapeSettings shape;
    shape.shape = t.shape;
    shape.laps = 1;
    settings.seed = t.seed;
    const sim::Simulator sim(sim::MakeShapeTrajectory(shape), camera, settings);
    std::vector<std::size_t> frames;
    for (std::size_t f = 0; f < sim.frameCount(); f += std::size_t(o.training_step))
      frames.push_back(f);
    for (cv::Mat& frame : RenderFrames(sim, frames)) r.training.push_back(std::move(frame));
  }
  sim::ShapeSettings loop;
  loop.laps = 2;
  settings.seed = o.places_seed;
  settings.lateral_offset = o.lateral_offset;
  const sim::Simulator sim(sim::MakeShapeTrajectory(loop), camera, settings);
  const std::size_t lap = sim.frameCount() / 2;
  std::vector<std::size_t> places, queries;
  for (std::size_t f = 0; f + std::size_t(o.query_shift) < lap; f += std::size_t(o.place_step)) {
    places.push_back(f);
    queries.push_back(lap + f + std::size_t(o.query_shift));
  }
  r.places = RenderFrames(sim, places);
  r.queries = RenderFrames(sim, queries);
  const auto positions = sim.groundTruth().positions();
  for (std::size_t f : places) r.place_positions.push_back(positions[f]);
  for (std::size_t f : queries) r.query_positions.push_back(positions[f]);
  return r;
}

struct PlaceDescriptors {
  std::vector<cv::Mat> training, places, queries;
};

inline PlaceDescriptors ExtractPlaces(const RenderedPlaces& r, TrainingExtractor& extractor) {
  PlaceDescriptors d;
  for (const cv::Mat& f : r.training) d.training.push_back(extractor.extract(f));
  for (const cv::Mat& f : r.places) d.places.push_back(extractor.extract(f));
  for (const cv::Mat& f : r.queries) d.queries.push_back(extractor.extract(f));
  return d;
}

struct RetrievalScore {
  double top1 = 0;    ///< share of queries whose best place lies within the radius
  double margin = 0;  ///< mean (best true score - best false score) / best true score
  double chance = 0;  ///< top1 of a random ranking: mean share of places within the radius
};

/// Stores the places, queries each revisit; a place within `radius` metres is a true match.
template <class Traits>
RetrievalScore ScoreRetrieval(const Vocabulary<Traits>& v, const PlaceDescriptors& d,
                              const RenderedPlaces& r, double radius) {
  Database db(v.scoring());
  for (const cv::Mat& p : d.places) db.add(v.transform(p));
  RetrievalScore s;
  for (std::size_t q = 0; q < d.queries.size(); ++q) {
    const auto results = db.query(v.transform(d.queries[q]), d.places.size());
    const auto is_true = [&](EntryId e) {
      return (r.place_positions[e] - r.query_positions[q]).norm() < radius;
    };
    double best_true = 0, best_false = 0;
    for (const QueryResult& res : results) {
      double& best = is_true(res.entry) ? best_true : best_false;
      best = std::max(best, res.score);
    }
    if (!results.empty() && is_true(results[0].entry)) s.top1 += 1;
    s.margin += best_true > 0 ? (best_true - best_false) / best_true : -1.0;
    std::size_t near = 0;
    for (std::size_t p = 0; p < d.places.size(); ++p) near += is_true(EntryId(p)) ? 1 : 0;
    s.chance += double(near) / double(d.places.size());
  }
  const double n = double(d.queries.size());
  s.top1 /= n;
  s.margin /= n;
  s.chance /= n;
  return s;
}

}  // namespace hgi::bow::testing
