// Provenance: where a model came from, stored in the model file (docs/MODEL_FORMAT.md).
// Free text for people; it never changes how a model classifies. A plain value.
#pragma once

#include <string>

namespace lookout::cascade {

struct Provenance {
  std::string tool;     // e.g. "lookout 0.1.0 train" (common/version.h)
  std::string created;  // UTC date and time, ISO 8601
  std::string data;     // the training data: lists, roots, counts, content hash
  std::string options;  // the training options, "key=value ..."
  std::string notes;    // anything else (e.g. the weighted cascade's calibration)

  bool operator==(const Provenance&) const = default;

  // The current UTC time as "2024-05-01T12:34:56Z"; when SOURCE_DATE_EPOCH is set (the
  // reproducible-builds convention: seconds since 1970), that time instead, so that the
  // same training gives the same model file byte for byte. A malformed value is ignored.
  static std::string NowUtc();
};

}  // namespace lookout::cascade
