// Model files (.lkm): the versioned, self-describing container of a classical or a weighted
// cascade, documented in docs/MODEL_FORMAT.md. A text header (magic, format version, kind,
// payload size, CRC-32 of the payload) followed by a JSON payload holding the HOG options,
// the window, the stages (stumps and alpha), for the weighted form omega_max and beta, and
// the provenance. Floats are written in shortest round-trip form: Load(Save(m)) == m,
// bit for bit (tested).
//
// Loading checks the magic, the version, the payload size (truncation), the checksum
// (corruption), then every field's presence, type, size and range; any failure throws
// ModelFileError with a message naming the file and what is wrong. Saving is atomic
// (lookout::WriteFileAtomically). Functions are thread-safe (no shared state).
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cascade/cascade_evaluator.h"
#include "cascade/classical_cascade.h"
#include "cascade/weighted_cascade.h"

namespace lookout::cascade {

// Version 2 added depth-2 trees (a stage's "splits"); a model of stumps is still written
// as version 1, byte for byte as before, so older builds keep reading it. Both are read.
// Version 3 adds a weighted model's colour verification stage ("verifier", cascade/
// colour_verifier.h); only models with one are written as 3.
inline constexpr int kModelFormatVersionVerifier = 3;
inline constexpr int kModelFormatVersion = 2;
inline constexpr int kModelFormatVersionStumps = 1;
inline constexpr std::string_view kModelMagic = "LOOKOUT-CASCADE-MODEL";
// The verifier's descriptor: the window's HOG from its grid, then its cells' L*u*v*
// (hogcore/window_channels.h).
inline constexpr const char* kVerifierFeatures = "hog+luv-cells";

// The format version SerializeModel writes for this cascade: 2 when a stage holds trees.
int ModelFormatVersionOf(const ClassicalCascade& c);

class ModelFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A loaded model: the classical cascade always; the weighted form when the file holds one
// (kind == kWeighted). For a weighted file, classical holds the same stages and alphas.
struct Model {
  CascadeRule kind = CascadeRule::kClassical;
  ClassicalCascade classical;
  std::optional<WeightedCascade> weighted;
};

std::string SerializeModel(const ClassicalCascade& cascade);
std::string SerializeModel(const WeightedCascade& cascade);
// `name` is used in error messages (the file name).
Model ParseModel(std::string_view bytes, const std::string& name = "model");

void SaveModel(const std::filesystem::path& path, const ClassicalCascade& cascade);
void SaveModel(const std::filesystem::path& path, const WeightedCascade& cascade);
Model LoadModel(const std::filesystem::path& path);
// Loads a weighted model; throws ModelFileError when the file holds a classical one.
WeightedCascade LoadWeightedModel(const std::filesystem::path& path);

}  // namespace lookout::cascade
