// Place recognition end to end on the rendered city: train a vocabulary on frames of one
// trajectory and world, store the first lap of a loop through another world, and query with
// its second lap (other parked cars, exposure and noise, 2.4 m past a stored frame). The true
// place must come first far more often than chance (about 1 in 20 here).

#include <gtest/gtest.h>

#include "hgi/bow/rendered_places.h"
#include "hgi/bow/training.h"
#include "test_data.h"

namespace hgi::bow {
namespace {

// A true place lies within this distance of the query: the two stored frames around it.
constexpr double kTrueRadiusM = 6.0;
// SuperPoint runs at this width in the test (multiple of 8), a third of the default's pixels.
constexpr int kSuperPointTestWidth = 320;

const testing::RenderedPlaces& Places() {
  static const testing::RenderedPlaces places = [] {
    testing::RenderedPlacesOptions o;
    o.training.resize(1);  // the first training render, every 20th frame: 40 frames
    o.training_step = 20;
    return testing::RenderPlaces(o);
  }();
  return places;
}

template <class Traits>
void ExpectRevisitsFoundFirst(TrainingExtractor& extractor, int depth, double min_top1) {
  const testing::PlaceDescriptors d = testing::ExtractPlaces(Places(), extractor);
  TrainingSettings settings = DefaultTrainingSettings(Traits::kType);
  settings.depth = depth;  // a small training set: fewer levels
  const Vocabulary<Traits> v = TrainVocabulary<Traits>(d.training, settings);
  const testing::RetrievalScore s = testing::ScoreRetrieval(v, d, Places(), kTrueRadiusM);
  ::testing::Test::RecordProperty(ToString(Traits::kType) + "_top1", std::to_string(s.top1));
  EXPECT_GE(s.top1, min_top1) << extractor.name() << ": chance " << s.chance;
  EXPECT_GT(s.top1, 10 * s.chance);
  EXPECT_GT(s.margin, 0.0);
}

TEST(Retrieval, OrbRevisitsOfTheRenderedCityRankTheTruePlaceFirst) {
  TrainingExtractor orb(DescriptorType::kBinary256, 1000);
  ExpectRevisitsFoundFirst<BinaryDescriptor256>(orb, 4, 0.8);
}

TEST(Retrieval, SalientRevisitsOfTheRenderedCityRankTheTruePlaceFirst) {
  feature::HgiFeatureSettings spectral;  // model-free saliency, whatever $HGI_MODELS holds
  spectral.saliency_backend = feature::SaliencyBackend::kSpectralResidual;
  TrainingExtractor salient(DescriptorType::kUint8x128, 1000, {}, spectral);
  ExpectRevisitsFoundFirst<ByteDescriptor128>(salient, 4, 0.6);
}

TEST(Retrieval, SiftRevisitsOfTheRenderedCityRankTheTruePlaceFirst) {
  TrainingExtractor sift(DescriptorType::kFloat128, 1000);
  ExpectRevisitsFoundFirst<FloatDescriptor128>(sift, 4, 0.8);
}

TEST(Retrieval, SuperPointRevisitsOfTheRenderedCityRankTheTruePlaceFirst) {
  HGI_REQUIRE_MODEL(model, "superpoint_v1.onnx");
  feature::ModelOptions models;
  models.superpoint_model = model;
  feature::HgiFeatureSettings narrow;  // a smaller working width keeps the test short
  narrow.superpoint.width = kSuperPointTestWidth;
  TrainingExtractor superpoint(DescriptorType::kFloat256, 500, models, narrow);
  ExpectRevisitsFoundFirst<FloatDescriptor256>(superpoint, 4, 0.8);
}

}  // namespace
}  // namespace hgi::bow
