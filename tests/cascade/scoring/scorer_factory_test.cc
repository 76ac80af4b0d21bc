#include "cascade/scoring/scorer_factory.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "cascade/model_file.h"
#include "cascade/scoring/cascade_window_scorer.h"
#include "cascade/scoring/linear_window_scorer.h"
#include "tests/test_support.h"

namespace lookout::scoring {
namespace {

std::filesystem::path Shipped(const std::string& name) {
  return std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / name;
}

// This test program registers nothing at start-up: a model loads by a plain call.
TEST(ScorerFactoryTest, LoadsAWeightedCascadeModelWithoutAnyRegistration) {
  const auto file = Shipped("inria_scene15_weighted.lkm");
  const auto scorer = MakeModelScorer(file);
  ASSERT_NE(scorer, nullptr);
  EXPECT_EQ(scorer->Name(), "inria_scene15_weighted");
  ASSERT_NE(scorer->Cascade(), nullptr);
  EXPECT_EQ(scorer->Cascade()->rule(), cascade::CascadeRule::kWeighted);
  EXPECT_EQ(scorer->Cascade()->weighted_score(), cascade::WeightedScore::kSignedConfidence);
  const cascade::Model model = cascade::LoadModel(file);
  EXPECT_EQ(scorer->Cascade()->num_stages(), int(model.classical.stages().size()));
  EXPECT_EQ(scorer->DecisionThreshold(), scorer->Cascade()->num_stages() - 0.5f);
  EXPECT_EQ(scorer->Hog(), model.classical.hog());

  const auto paper = MakeModelScorer(file, cascade::WeightedScore::kConfidence);
  EXPECT_EQ(paper->Cascade()->weighted_score(), cascade::WeightedScore::kConfidence);
}

TEST(ScorerFactoryTest, AClassicalModelGetsTheClassicalRule) {
  const auto scorer = MakeModelScorer(Shipped("inria_scene15_cascade.lkm"));
  ASSERT_NE(scorer->Cascade(), nullptr);
  EXPECT_EQ(scorer->Cascade()->rule(), cascade::CascadeRule::kClassical);
}

TEST(ScorerFactoryTest, ModelFileErrorsNameTheFile) {
  const auto dir = testing::ScratchDir("models");
  try {
    MakeModelScorer(dir / "absent.lkm");
    FAIL() << "no error for a missing file";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("absent.lkm"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "junk.lkm") << "not a model\n";
  try {
    MakeModelScorer(dir / "junk.lkm");
    FAIL() << "no error for a damaged file";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("junk.lkm"), std::string::npos) << e.what();
  }
}

TEST(ScorerFactoryTest, PeersByName) {
  EXPECT_EQ(PeerNames(), (std::vector<std::string>{"opencv-default", "dt-svm"}));
  const auto opencv = MakePeerScorer("opencv-default");
  EXPECT_EQ(opencv->Name(), "opencv-default");
  EXPECT_EQ(opencv->Cascade(), nullptr);
  EXPECT_EQ(opencv->Hog(), hog::HogOptions::OpenCvCompatible());
  const auto svm = MakePeerScorer("dt-svm", Shipped("dt-svm.lsvm"));
  EXPECT_EQ(svm->Cascade(), nullptr);
  EXPECT_EQ(svm->Hog().DescriptorSize(), 3780);
  EXPECT_THROW(MakePeerScorer("nobody"), std::invalid_argument);
  EXPECT_THROW(MakePeerScorer("opencv-default", Shipped("dt-svm.lsvm")), std::invalid_argument);
  EXPECT_THROW(MakePeerScorer("dt-svm", testing::ScratchDir("svm") / "absent.lsvm"), std::runtime_error);
}

TEST(ScorerFactoryTest, FindsShippedModelsThroughLookoutModels) {
  const auto dir = testing::ScratchDir("shipped");
  std::ofstream(dir / "mine.lkm") << "x";
  ::setenv("LOOKOUT_MODELS", dir.c_str(), 1);
  const auto found = FindShippedModel("mine.lkm");
  EXPECT_THROW(FindShippedModel("no-such-model.lkm"), std::runtime_error);
  ::unsetenv("LOOKOUT_MODELS");
  EXPECT_EQ(found, (dir / "mine.lkm").lexically_normal());
}

}  // namespace
}  // namespace lookout::scoring
