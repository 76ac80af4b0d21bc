#include "train/cascade_trainer.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "cascade/cascade_evaluator.h"
#include "cascade/model_file.h"
#include "common/atomic_file.h"
#include "datasets/list_file.h"
#include "hogcore/hog_extractor.h"
#include "tests/test_support.h"
#include "tests/train/synthetic_data.h"
#include "train/checkpoint.h"

namespace lookout::train {
namespace {

using testing::FastOptions;
using testing::WriteSyntheticSet;

// Held-out checks of a trained cascade: how many of the set's positive crops it keeps, and
// how many of every window of its negative images it accepts (of how many).
int HeldOutPositivesKept(const cascade::ClassicalCascade& c, const testing::SyntheticSet& held,
                         const hog::HogOptions& ho, int* count) {
  const auto pos = LoadPositiveWindows(held.pos_list, held.pos_list.parent_path(), ho, false);
  int kept = 0;
  for (int i = 0; i < pos.count; ++i) kept += c.Accepts(pos.descriptors.data() + size_t(i) * pos.descriptor_size);
  *count = pos.count;
  return kept;
}

int64_t HeldOutNegativesAccepted(const cascade::ClassicalCascade& c, const testing::SyntheticSet& held,
                                 const hog::HogOptions& ho, int64_t* windows) {
  const cascade::CascadeEvaluator ev(c);
  const hog::HogExtractor hog(ho);
  int64_t accepted = 0;
  *windows = 0;
  for (const auto& e : datasets::ReadListFile(held.neg_list, held.neg_list.parent_path())) {
    const hog::HogGrid g = hog.Compute(cv::imread(e.path.string(), cv::IMREAD_GRAYSCALE));
    for (int cy = 0; cy < g.windows_y(); ++cy)
      for (int cx = 0; cx < g.windows_x(); ++cx, ++*windows) accepted += ev.Evaluate(g, cx, cy).accepted;
  }
  return accepted;
}

TEST(CascadeTrainerTest, SeparatesTheSyntheticClasses) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 80, 40, 1);
  const auto held = WriteSyntheticSet(dir / "held", 40, 8, 2);
  TrainOptions o = FastOptions(set, dir / "out");
  o.num_negatives = 250;
  o.max_weak_per_stage = 20;
  const TrainResult r = TrainCascade(o, LoadTrainingData(o), false);
  ASSERT_EQ(r.stop, StopReason::kCompleted) << r.message;
  ASSERT_EQ(r.cascade.num_stages(), 3u);
  for (const StageStats& s : r.stages) {
    EXPECT_GE(s.hit_rate, o.min_hit_rate);  // each stage keeps d of its positives
    EXPECT_LE(s.weak, o.max_weak_per_stage);
  }
  // Held-out data: positives kept, negative windows rejected.
  int count = 0;
  EXPECT_GE(HeldOutPositivesKept(r.cascade, held, o.hog, &count), 0.9 * count) << StageStatsCsv(r.stages);
  int64_t windows = 0;
  const int64_t accepted = HeldOutNegativesAccepted(r.cascade, held, o.hog, &windows);
  EXPECT_LE(accepted, 0.1 * windows) << accepted << " of " << windows;
  // The saved model is the returned one.
  EXPECT_TRUE(cascade::LoadModel(r.model_path).classical.SameClassifier(r.cascade));
}

TEST(CascadeTrainerTest, SameModelWhateverTheThreadCount) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 60, 12, 3);
  TrainOptions a = FastOptions(set, dir / "one");
  a.threads = 1;
  TrainOptions b = FastOptions(set, dir / "two");
  b.threads = 2;
  const TrainingData data = LoadTrainingData(a);
  const TrainResult ra = TrainCascade(a, data, false);
  const TrainResult rb = TrainCascade(b, LoadTrainingData(b), false);
  ASSERT_GT(ra.cascade.num_stumps(), 3u);
  EXPECT_TRUE(ra.cascade.SameClassifier(rb.cascade));
  EXPECT_EQ(cascade::SerializeModel(ra.cascade.WithProvenance({})),
            cascade::SerializeModel(rb.cascade.WithProvenance({})));
  // A different seed draws other negatives, hence another model.
  TrainOptions c = FastOptions(set, dir / "seed");
  c.seed = 99;
  EXPECT_FALSE(TrainCascade(c, data, false).cascade.SameClassifier(ra.cascade));
}

// --tree-depth 2: every stage holds trees, the held-out classes are still separated, the
// file is format 2 with the depth in its provenance, and the thread count changes nothing.
TEST(CascadeTrainerTest, DepthTwoTreesTrainDeterministicallyAndSeparateTheClasses) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 80, 40, 1);
  const auto held = WriteSyntheticSet(dir / "held", 40, 8, 2);
  TrainOptions a = FastOptions(set, dir / "one");
  a.num_negatives = 250;
  a.max_weak_per_stage = 20;
  a.tree_depth = 2;
  a.threads = 1;
  TrainOptions b = a;
  b.threads = 2;
  b.output_dir = dir / "two";
  const TrainResult ra = TrainCascade(a, LoadTrainingData(a), false);
  // Trees reject faster than stumps: these few images may run out before the third stage.
  ASSERT_GE(ra.cascade.num_stages(), 2u) << ra.message;
  for (const cascade::Stage& st : ra.cascade.stages()) EXPECT_TRUE(st.trees());
  // Trees fit these 80 crops more closely than stumps: the held-out bar is 0.8 (measured
  // 0.875-0.9 across builds; the sanitizer build's rounding trains a slightly other model),
  // with the held-out negative windows checked as for stumps.
  int count = 0;
  EXPECT_GE(HeldOutPositivesKept(ra.cascade, held, a.hog, &count), 0.8 * count) << StageStatsCsv(ra.stages);
  int64_t windows = 0;
  const int64_t accepted = HeldOutNegativesAccepted(ra.cascade, held, a.hog, &windows);
  EXPECT_LE(accepted, 0.1 * windows) << accepted << " of " << windows;
  const std::string bytes = ReadFile(ra.model_path);
  EXPECT_NE(bytes.find("\nformat 2\n"), std::string::npos);
  EXPECT_NE(ra.cascade.provenance().options.find("tree_depth=2"), std::string::npos);
  EXPECT_TRUE(cascade::LoadModel(ra.model_path).classical.SameClassifier(ra.cascade));
  const TrainResult rb = TrainCascade(b, LoadTrainingData(b), false);
  EXPECT_EQ(cascade::SerializeModel(ra.cascade.WithProvenance({})),
            cascade::SerializeModel(rb.cascade.WithProvenance({})));
  TrainOptions bad = a;
  bad.tree_depth = 3;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(CascadeTrainerTest, StopsWithAValidModelWhenNegativesRunOut) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 60, 6, 4);
  TrainOptions o = FastOptions(set, dir / "out");
  o.num_stages = 40;
  o.num_negatives = 100;
  const TrainResult r = TrainCascade(o, LoadTrainingData(o), false);
  ASSERT_EQ(r.stop, StopReason::kNegativesExhausted);
  const size_t k = r.cascade.num_stages();
  EXPECT_LT(k, 40u);
  EXPECT_NE(r.message.find("exhausted at stage " + std::to_string(k + 1)), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("windows"), std::string::npos);
  const cascade::Model m = cascade::LoadModel(r.model_path);
  EXPECT_EQ(m.classical.num_stages(), k);
  EXPECT_TRUE(m.classical.SameClassifier(r.cascade));
  const Checkpoint ck = Checkpoint::Load(o.output_dir);
  EXPECT_TRUE(ck.finished);
  EXPECT_EQ(ck.stages_done, static_cast<int>(k));
}

// --final-stage-weak: where the plain run stops at stage k + 1, the same run boosts stage
// k + 1 on the negatives left, with more weak classifiers than the per-stage cap, and ends:
// its first k stages are the plain run's, bit for bit.
TEST(CascadeTrainerTest, AFinalStageUsesTheNegativesLeft) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 60, 6, 4);
  TrainOptions o = FastOptions(set, dir / "plain");
  o.num_stages = 40;
  o.num_negatives = 100;
  const TrainResult plain = TrainCascade(o, LoadTrainingData(o), false);
  ASSERT_EQ(plain.stop, StopReason::kNegativesExhausted);
  const size_t k = plain.cascade.num_stages();
  TrainOptions f = o;
  f.output_dir = dir / "final";
  f.final_stage_weak = 3 * o.max_weak_per_stage;
  f.final_stage_false_alarm = 0.0;
  f.final_stage_min_negatives = 5;
  const TrainResult r = TrainCascade(f, LoadTrainingData(f), false);
  ASSERT_EQ(r.stop, StopReason::kNegativesExhausted) << r.message;
  ASSERT_EQ(r.cascade.num_stages(), k + 1) << r.message;
  EXPECT_TRUE(r.cascade.Prefix(k).SameClassifier(plain.cascade));
  EXPECT_NE(r.message.find("final stage"), std::string::npos) << r.message;
  EXPECT_LT(r.stages.back().negatives, o.num_negatives);
  EXPECT_GE(r.stages.back().negatives, 5);
  EXPECT_LE(r.stages.back().weak, f.final_stage_weak);
  EXPECT_NE(r.cascade.provenance().options.find("final_weak="), std::string::npos);
  EXPECT_TRUE(cascade::LoadModel(r.model_path).classical.SameClassifier(r.cascade));
  EXPECT_TRUE(Checkpoint::Load(f.output_dir).finished);
}

// --part-negatives: each stage takes its share of windows on parts of the positives (while
// they last) and the photographs the rest; the run is deterministic, says so in its
// provenance and stage table, and a run without it mines none.
TEST(CascadeTrainerTest, PartNegativesTakeTheirShareOfEachStage) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 60, 10, 7);
  TrainOptions o = FastOptions(set, dir / "a");
  o.num_stages = 2;
  o.neg_scale_max = 2.0;  // the 64x128 crops' cuts hold a window from 1.55 up
  o.part_negative_share = 0.3;
  const TrainingData data = LoadTrainingData(o);
  ASSERT_EQ(data.part_images.size(), 2u * 60);
  const TrainResult r = TrainCascade(o, data, false);
  ASSERT_EQ(r.stages.size(), 2u) << r.message;
  EXPECT_EQ(r.stages[0].part_negatives, 30);
  EXPECT_EQ(r.stages[0].negatives, o.num_negatives);
  EXPECT_GT(r.stages[1].part_negatives, 0);
  EXPECT_LE(r.stages[1].part_negatives, 30);
  EXPECT_NE(r.cascade.provenance().options.find(" part_negatives=0."), std::string::npos);
  EXPECT_NE(ReadFile(o.output_dir / "stages.csv").find(",part_negatives\n"), std::string::npos);
  EXPECT_EQ(Checkpoint::Load(o.output_dir).stats, r.stages);
  TrainOptions again = o;
  again.output_dir = dir / "b";
  EXPECT_TRUE(TrainCascade(again, LoadTrainingData(again), false).cascade.SameClassifier(r.cascade));
  TrainOptions none = o;
  none.output_dir = dir / "c";
  none.part_negative_share = 0;
  const TrainResult n = TrainCascade(none, LoadTrainingData(none), false);
  EXPECT_EQ(n.stages[0].part_negatives, 0);
  EXPECT_FALSE(n.cascade.SameClassifier(r.cascade));
}

TEST(CascadeTrainerTest, AcceptanceBoundStopsTraining) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 60, 16, 5);
  TrainOptions o = FastOptions(set, dir / "out");
  o.num_stages = 10;
  o.min_acceptance_ratio = 0.3;
  const TrainResult r = TrainCascade(o, LoadTrainingData(o), false);
  ASSERT_EQ(r.stop, StopReason::kAcceptanceBelowBound) << r.message;
  EXPECT_NE(r.message.find("below --min-acceptance"), std::string::npos);
}

TEST(CascadeTrainerTest, ResumeRefusesOtherOptionsAndAnOccupiedFolder) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 40, 8, 6);
  TrainOptions o = FastOptions(set, dir / "out");
  o.num_stages = 1;
  const TrainingData data = LoadTrainingData(o);
  TrainCascade(o, data, false);
  try {
    TrainCascade(o, data, false);
    FAIL() << "a second run into the same folder must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos);
  }
  TrainOptions other = o;
  other.max_false_alarm = 0.4;
  try {
    TrainCascade(other, data, true);
    FAIL() << "resume with other options must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("f=0.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("f=0.4"), std::string::npos) << e.what();
  }
  TrainingData changed = data;
  changed.hash ^= 1;
  EXPECT_THROW(TrainCascade(o, changed, true), std::runtime_error);
  // Same options and data: a finished run resumes to the same model.
  EXPECT_NE(TrainCascade(o, data, true).message.find("already finished"), std::string::npos);
}

TEST(CascadeTrainerTest, TooFewPositivesAreRefusedWithTheReason) {
  const auto dir = lookout::testing::ScratchDir("t");
  const auto set = WriteSyntheticSet(dir / "train", 10, 2, 7);
  TrainOptions o = FastOptions(set, dir / "out");
  try {
    LoadTrainingData(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("too few positives: 10"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lookout::train
