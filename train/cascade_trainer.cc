#include "train/cascade_trainer.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cascade/model_file.h"
#include "common/atomic_file.h"
#include "common/version.h"
#include "train/checkpoint.h"
#include "train/negative_miner.h"
#include "train/stage_booster.h"

namespace lookout::train {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// The option tokens that differ between two canonical strings, for the resume refusal.
std::string Differences(const std::string& stored, const std::string& given) {
  auto tokens = [](const std::string& s) {
    std::vector<std::string> t;
    std::istringstream in(s);
    for (std::string w; in >> w;) t.push_back(w);
    return t;
  };
  const auto a = tokens(stored), b = tokens(given);
  std::string out;
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "", y = i < b.size() ? b[i] : "";
    if (x != y) out += "\n  checkpoint " + x + "  vs  now " + y;
  }
  return out;
}

cascade::Provenance MakeProvenance(const TrainOptions& o, const TrainingData& data,
                                   const std::string& notes) {
  return {std::string(kProgramVersion) + " train", cascade::Provenance::NowUtc(), data.Describe(o), o.Canonical(),
          notes};
}

}  // namespace

TrainResult TrainCascade(const TrainOptions& o, const TrainingData& data, bool resume,
                         const TrainCallbacks& cb) {
  o.Validate();
  if (o.output_dir.empty()) throw std::invalid_argument("TrainOptions.output_dir is required");
  const auto start = Clock::now();
  std::unique_ptr<tbb::global_control> threads;
  if (o.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    o.threads);
  std::filesystem::create_directories(o.output_dir);
  const auto model_path = o.output_dir / "cascade.lkm";
  const std::string canonical = o.Canonical();
  const uint64_t options_hash = Fnv1a(canonical.data(), canonical.size());

  TrainResult result;
  result.model_path = model_path;
  Checkpoint ck;
  ck.options = canonical;
  ck.options_hash = options_hash;
  ck.data_hash = data.hash;
  cascade::ClassicalCascade cascade(o.hog, {}, MakeProvenance(o, data, ""));
  const bool has_checkpoint = std::filesystem::exists(Checkpoint::PathIn(o.output_dir));
  if (resume) {
    if (!has_checkpoint)
      throw std::runtime_error("--resume " + o.output_dir.string() + ": no checkpoint.json there");
    Checkpoint stored = Checkpoint::Load(o.output_dir);
    if (stored.options_hash != options_hash || stored.options != canonical)
      throw std::runtime_error("--resume " + o.output_dir.string() +
                               ": the options differ from the checkpoint's; rerun with the "
                               "stored options or start a new output folder:" +
                               Differences(stored.options, canonical));
    if (stored.data_hash != data.hash)
      throw std::runtime_error("--resume " + o.output_dir.string() +
                               ": the training data differ from the checkpoint's (content "
                               "hash changed); restore the data or start a new output folder");
    // A checkpoint of zero stages (written at the start) needs no model: the run starts
    // over from nothing, as it would have.
    if (stored.stages_done > 0) {
      const cascade::Model m = cascade::LoadModel(model_path);
      if (m.classical.num_stages() < static_cast<size_t>(stored.stages_done))
        throw std::runtime_error(model_path.string() + " holds " +
                                 std::to_string(m.classical.num_stages()) +
                                 " stages but the checkpoint counts " +
                                 std::to_string(stored.stages_done));
      // A kill between the model and the checkpoint writes leaves one stage more in the
      // model: it is dropped and retrained (training is deterministic).
      cascade = m.classical.Prefix(stored.stages_done);
    }
    ck = stored;
    result.resumed_stages = stored.stages_done;
    if (stored.finished) {
      result.cascade = cascade;
      result.stages = stored.stats;
      result.message = "already finished: " + stored.stop_message;
      return result;
    }
  } else if (has_checkpoint) {
    throw std::runtime_error(o.output_dir.string() +
                             " already holds a training run (checkpoint.json); continue it "
                             "with --resume " + o.output_dir.string() +
                             " or choose another output folder");
  }
  if (!resume) {
    // A checkpoint of zero stages at once: from here on the folder is a run in progress,
    // so a run killed before its first stage is ended is resumed, not refused or lost.
    ck.Save(o.output_dir);
  }

  const int D = data.descriptor_size;
  const size_t num_pos_all = data.num_positives;
  auto pos_row = [&](size_t i) { return data.positives.data() + i * D; };
  const NegativeMiner miner(data.negative_images, o);
  // Windows on parts of people (--part-negatives): their own miner, asked first for their
  // share; the photographs' miner fills the rest. Both follow the same (seed, stage) order
  // rules, so a resumed run mines what the uninterrupted one did.
  const NegativeMiner part_miner(data.part_images, o);
  const int part_wanted =
      data.part_images.empty() ? 0
                               : static_cast<int>(std::lround(o.part_negative_share * o.num_negatives));

  auto finish = [&](StopReason why, const std::string& message) {
    ck.finished = true;
    ck.stop_message = message;
    cascade = cascade.WithProvenance(MakeProvenance(o, data, message));
    cascade::SaveModel(model_path, cascade);
    ck.Save(o.output_dir);
    result.cascade = cascade;
    result.stages = ck.stats;
    result.stop = why;
    result.message = message;
    result.seconds = Seconds(start);
    return result;
  };

  for (int k = ck.stages_done; k < o.num_stages; ++k) {
    const auto stage_start = Clock::now();
    const std::string tag = "stage " + std::to_string(k + 1) + "/" + std::to_string(o.num_stages);
    // Positives: those every earlier stage keeps (the same test as at run time).
    std::vector<const float*> pos;
    for (size_t i = 0; i < num_pos_all; ++i)
      if (cascade.Accepts(pos_row(i))) pos.push_back(pos_row(i));

    MiningResult parts;
    if (part_wanted > 0)
      parts = part_miner.Mine(cascade, k, part_wanted, ck.expected_acceptance, cb.progress);
    const MiningResult mined = miner.Mine(cascade, k, o.num_negatives - parts.count,
                                          ck.expected_acceptance, cb.progress);
    const double mining_s = Seconds(stage_start);
    const int total_negatives = mined.count + parts.count;
    // A final stage on the negatives left (--final-stage-weak): boosted below, then stop.
    const bool final_stage = total_negatives < o.num_negatives && o.final_stage_weak > 0 &&
                             total_negatives >= o.final_stage_min_negatives;
    if (total_negatives < o.num_negatives && !final_stage) {
      std::ostringstream m;
      m << "negatives exhausted at stage " << k + 1 << ": the " << data.negative_images.size()
        << " negative images" << (o.mirror_negatives ? " and their mirrors" : "") << " ("
        << miner.total_windows() << " windows at all positions and scales) supplied only "
        << mined.windows_accepted << " windows accepted by the " << k << " stages so far"
        << (parts.count > 0 ? " (and " + std::to_string(parts.count) + " on parts of people)" : "")
        << ", " << o.num_negatives << " needed (scanned " << mined.windows_scanned
        << ", acceptance ratio " << mined.AcceptanceRatio() << "). The model with " << k
        << " stages is saved in " << model_path.string()
        << " and is valid. To train deeper: add more (and harder) negative images, raise "
           "--neg-scale-max or lower --neg-scale-step for more windows, or lower --negatives.";
      return finish(StopReason::kNegativesExhausted, m.str());
    }
    if (k > 0 && mined.AcceptanceRatio() < o.min_acceptance_ratio) {
      std::ostringstream m;
      m << "stopped at stage " << k + 1 << ": the " << k
        << " stages so far accept a share " << mined.AcceptanceRatio()
        << " of the negative windows (" << mined.windows_accepted << " of "
        << mined.windows_scanned << "), below --min-acceptance " << o.min_acceptance_ratio
        << ". The model with " << k << " stages is saved in " << model_path.string()
        << ". Lower --min-acceptance to train deeper.";
      return finish(StopReason::kAcceptanceBelowBound, m.str());
    }

    // Gentle AdaBoost on this stage's samples (SPEC §4): positives then negatives.
    const auto boost_start = Clock::now();
    const size_t np = pos.size(), nn = static_cast<size_t>(total_negatives);
    std::vector<const float*> samples = pos;
    for (int i = 0; i < mined.count; ++i) samples.push_back(mined.descriptors.data() + size_t(i) * D);
    for (int i = 0; i < parts.count; ++i) samples.push_back(parts.descriptors.data() + size_t(i) * D);
    StageBooster booster(samples, static_cast<int>(np), D, o.min_hit_rate, o.tree_depth);
    const int max_weak = final_stage ? o.final_stage_weak : o.max_weak_per_stage;
    const double max_fa = final_stage ? o.final_stage_false_alarm : o.max_false_alarm;
    while (static_cast<int>(booster.size()) < max_weak) {
      booster.AddWeak();
      if (cb.progress)
        cb.progress({tag + (final_stage ? ": boosting the final stage (false alarm " : ": boosting (false alarm ") +
                         std::to_string(booster.false_alarm()).substr(0, 5) + ")",
                     static_cast<int64_t>(booster.size()), max_weak});
      if (booster.false_alarm() <= max_fa) break;
    }
    const double fa = booster.false_alarm();
    const cascade::Stage stage = booster.MakeStage();

    StageStats st;
    st.stage = k + 1;
    st.weak = static_cast<int>(booster.size());
    st.reached_false_alarm = fa <= max_fa;
    st.positives = static_cast<int>(np);
    st.negatives = static_cast<int>(nn);
    st.part_negatives = parts.count;
    size_t hits = 0;
    for (const float* p : pos) hits += stage.Passes(p);
    st.hit_rate = double(hits) / double(np);
    st.false_alarm = fa;
    st.windows_scanned = mined.windows_scanned;
    st.windows_accepted = mined.windows_accepted;
    st.acceptance_ratio = mined.AcceptanceRatio();
    st.mining_seconds = mining_s;
    st.boosting_seconds = Seconds(boost_start);

    cascade = cascade.WithStage(stage).WithProvenance(MakeProvenance(o, data, ""));
    size_t kept = 0;
    for (size_t i = 0; i < num_pos_all; ++i) kept += cascade.Accepts(pos_row(i));
    st.cumulative_hit_rate = double(kept) / double(num_pos_all);
    st.wall_seconds = Seconds(stage_start);

    // Model first, then the table, then the checkpoint: a kill between them is recovered
    // on resume (see above).
    cascade::SaveModel(model_path, cascade);
    ck.stats.push_back(st);
    ck.stages_done = k + 1;
    ck.expected_acceptance *= fa;
    WriteFileAtomically(o.output_dir / "stages.csv", StageStatsCsv(ck.stats));
    ck.Save(o.output_dir);
    if (cb.on_stage) cb.on_stage(st);
    if (o.checkpoint_pause_ms > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(o.checkpoint_pause_ms));
    if (final_stage) {
      std::ostringstream m;
      m << "negatives exhausted at stage " << k + 1 << ": the " << data.negative_images.size()
        << " negative images" << (o.mirror_negatives ? " and their mirrors" : "") << " ("
        << miner.total_windows() << " windows at all positions and scales) supplied only "
        << mined.windows_accepted << " windows accepted by the " << k << " stages before it, "
        << o.num_negatives << " needed (acceptance ratio " << mined.AcceptanceRatio()
        << "); stage " << k + 1 << " is the final stage (--final-stage-weak), "
        << booster.size() << " weak classifiers trained on those " << nn
        << " negatives, false alarm " << fa << ". The model with " << k + 1
        << " stages is saved in " << model_path.string() << " and is valid.";
      return finish(StopReason::kNegativesExhausted, m.str());
    }
  }
  std::ostringstream m;
  m << "completed " << cascade.num_stages() << " stages, " << cascade.num_stumps()
    << " weak classifiers; training hit rate " << (ck.stats.empty() ? 1.0 : ck.stats.back().cumulative_hit_rate)
    << ", expected false-alarm rate " << ck.expected_acceptance;
  return finish(StopReason::kCompleted, m.str());
}

}  // namespace lookout::train
