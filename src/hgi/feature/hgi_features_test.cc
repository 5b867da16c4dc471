#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hgi/feature/hgi_features.h"
#include "hgi/util/error.h"

namespace hgi::feature {
namespace {

// A textured scene (blobs and lines) seen with a horizontal shift, standing in for a camera
// that moves between frames.
cv::Mat Scene(int shift) {
  cv::Mat big(300, 460, CV_8U, cv::Scalar(90));
  cv::RNG rng(5);
  for (int i = 0; i < 120; ++i) {
    const cv::Point c(rng.uniform(0, big.cols), rng.uniform(0, big.rows));
    cv::circle(big, c, rng.uniform(3, 14), cv::Scalar(rng.uniform(0, 255)), cv::FILLED,
               cv::LINE_AA);
    cv::line(big, c, c + cv::Point(rng.uniform(-40, 40), rng.uniform(-40, 40)),
             cv::Scalar(rng.uniform(0, 255)), 2);
  }
  return big(cv::Rect(20 + shift, 20, 400, 240)).clone();
}

HgiFeatureExtractor ModelFreeExtractor(const HgiFeatureSettings& s = {}) {
  return HgiFeatureExtractor(
      s, std::make_unique<SiftExtractor>(s.superpoint.postprocess.max_keypoints),
      std::make_unique<SpectralResidualSaliency>(s.spectral_residual));
}

TEST(HgiFeatureSettings, DefaultsAreThePapers) {
  const HgiFeatureSettings s = HgiFeatureSettings::FromSettings(io::Settings());
  EXPECT_DOUBLE_EQ(s.superpoint.postprocess.confidence_threshold, 0.015);
  EXPECT_EQ(s.superpoint.postprocess.nms_radius, 4);
  EXPECT_EQ(s.superpoint.postprocess.border, 4);
  EXPECT_EQ(s.superpoint.postprocess.max_keypoints, 1000);
  EXPECT_DOUBLE_EQ(s.diversity.T, 50);
  EXPECT_EQ(s.diversity.N, 10);
  EXPECT_DOUBLE_EQ(s.diversity.s_min, 0.6);
  EXPECT_EQ(s.salient_keypoints.max_keypoints, 1000);
  EXPECT_EQ(s.salient_keypoints.patch_size, 8);
  EXPECT_EQ(s.salient_keypoints.subdivisions, 3);
  EXPECT_EQ(s.salient_descriptor.blur_size, 5);
  EXPECT_DOUBLE_EQ(s.salient_descriptor.smoothing_w, 0.3);
  EXPECT_EQ(s.superpoint.width % 8, 0);
}

TEST(HgiFeatureSettings, KeysAreReadAndValidated) {
  const io::Settings file = io::Settings::FromString(
      "HGI.SuperPoint.width: 320\nHGI.SuperPoint.backend: sift\nHGI.Diversity.T: 7.5\n"
      "HGI.Diversity.distance: squared\nHGI.Saliency.backend: spectral\nHGI.Saliency.resize: "
      "stretch\n"
      "HGI.Salient.maxKeypoints: 200\nHGI.SalientDescriptor.w: 0.25\nHGI.modelsDir: /models\n");
  const HgiFeatureSettings s = HgiFeatureSettings::FromSettings(file);
  EXPECT_EQ(s.superpoint.width, 320);
  EXPECT_EQ(s.geometric_backend, GeometricBackend::kSift);
  EXPECT_DOUBLE_EQ(s.diversity.T, 7.5);
  EXPECT_EQ(s.diversity.distance, DiversityDistance::kSquared);
  EXPECT_EQ(s.saliency_backend, SaliencyBackend::kSpectralResidual);
  EXPECT_EQ(s.onnx_saliency.resize, SaliencyResize::kStretch);
  EXPECT_EQ(s.salient_keypoints.max_keypoints, 200);
  EXPECT_DOUBLE_EQ(s.salient_descriptor.smoothing_w, 0.25);
  EXPECT_EQ(s.models_dir, "/models");
  EXPECT_TRUE(file.unreadKeys().empty());

  for (const char* bad :
       {"HGI.SuperPoint.width: 500", "HGI.SuperPoint.backend: orb", "HGI.Diversity.distance: cubic",
        "HGI.SalientDescriptor.blurSize: 4", "HGI.Salient.patchSize: 4",
        "HGI.Saliency.resize: crop", "HGI.SuperPoint.threshold: 1.5"}) {
    try {
      HgiFeatureSettings::FromSettings(io::Settings::FromString(bad, "bad.yaml"));
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.yaml: HGI.", 0), 0u) << e.what();
    }
  }
}

TEST(HgiFeatureExtractor, EveryThirdFrameIsAnHgiFrame) {
  EXPECT_FALSE(IsHgiFrame(0));
  EXPECT_TRUE(IsHgiFrame(1));
  EXPECT_FALSE(IsHgiFrame(2));
  EXPECT_TRUE(IsHgiFrame(4));

  HgiFeatureExtractor extractor = ModelFreeExtractor();
  std::vector<std::size_t> emitted;
  for (std::size_t i = 0; i < 7; ++i) {
    const auto h = extractor.addFrame(i, Scene(static_cast<int>(3 * i)));
    if (!h) continue;
    emitted.push_back(h->frame);
    EXPECT_TRUE(IsHgiFrame(h->frame));
    EXPECT_EQ(h->triple[0].frame + 1, h->frame);
    EXPECT_EQ(h->triple[2].frame, h->frame + 1);
    // Merged down to the centre's count before filtering (the union is larger).
    EXPECT_EQ(h->geometric.features.size(), h->triple[1].raw.size());
    EXPECT_GT(h->salient.descriptors.rows, 0);
    EXPECT_EQ(h->salient.descriptors.cols, kSalientDescriptorSize);
    EXPECT_EQ(static_cast<std::size_t>(h->salient.descriptors.rows), h->salient.keypoints.size());
    for (const char* stage : {"sift", "diversity_filter", "triple_merge", "saliency_model",
                              "salient_keypoints", "salient_descriptors"})
      EXPECT_GT(h->times.ms(stage), 0) << stage;
  }
  EXPECT_EQ(emitted, (std::vector<std::size_t>{1, 4}));
}

TEST(HgiFeatureExtractor, AGapDropsTheUnfinishedTriple) {
  HgiFeatureExtractor extractor = ModelFreeExtractor();
  EXPECT_FALSE(extractor.addFrame(0, Scene(0)));
  EXPECT_FALSE(extractor.addFrame(1, Scene(3)));
  EXPECT_FALSE(extractor.addFrame(5, Scene(6)));  // frames 2-4 skipped: no HGI frame 1
  EXPECT_FALSE(extractor.addFrame(6, Scene(9)));
  EXPECT_FALSE(extractor.addFrame(7, Scene(12)));
  const auto h = extractor.addFrame(8, Scene(15));
  ASSERT_TRUE(h);
  EXPECT_EQ(h->frame, 7u);
}

}  // namespace
}  // namespace hgi::feature
