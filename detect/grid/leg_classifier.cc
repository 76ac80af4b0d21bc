#include "detect/grid/leg_classifier.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "common/atomic_file.h"
#include "common/shortest_number.h"

namespace lookout::grid {
namespace {

std::string OneLine(const std::string& s) {
  std::string t = s;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  return t;
}

// Reads the file line by line; every failure names the file, the line and the field.
class LineReader {
 public:
  LineReader(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw LegModelError(name_ + ":" + std::to_string(line_) + ": " + what);
  }
  // The next line, which must start with `key`; returns what follows the key and a space.
  std::string Next(const std::string& key) {
    if (pos_ >= text_.size()) {
      ++line_;
      Fail("missing field '" + key + "' (the file ends early)");
    }
    const size_t end = text_.find('\n', pos_);
    std::string line(text_.substr(pos_, end == std::string_view::npos ? std::string_view::npos : end - pos_));
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_;
    if (line == key) return "";
    if (line.rfind(key + " ", 0) != 0) Fail("expected field '" + key + "', found '" + line.substr(0, 40) + "'");
    return line.substr(key.size() + 1);
  }
  template <class T>
  T Number(const std::string& text, const std::string& field) const {
    T v{};
    const char* b = text.data();
    const char* e = b + text.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e) Fail("field '" + field + "': not a number: '" + text + "'");
    if constexpr (std::is_floating_point_v<T>)
      if (!std::isfinite(v)) Fail("field '" + field + "': not finite: '" + text + "'");
    return v;
  }
  std::vector<std::string> Words(const std::string& text) const {
    std::vector<std::string> w;
    std::istringstream in(text);
    for (std::string s; in >> s;) w.push_back(s);
    return w;
  }
  bool AtEnd() const { return pos_ >= text_.size(); }
  int line() const { return line_; }

 private:
  std::string_view text_;
  std::string name_;
  size_t pos_ = 0;
  int line_ = 0;
};

}  // namespace

std::string SerializeLegModel(const LegModel& m) {
  std::ostringstream out;
  out << kLegModelMagic << "\nformat " << kLegModelFormatVersion << "\nfeatures " << kLegFeatureCount;
  for (auto n : kLegFeatureNames) out << ' ' << n;
  out << "\njump_distance_m " << ShortestText(m.segments.jump_distance_m) << "\nmin_points "
      << m.segments.min_points << "\ndecision_threshold " << ShortestText(m.decision_threshold)
      << "\ndata " << OneLine(m.data) << "\noptions " << OneLine(m.options) << "\nfigures "
      << OneLine(m.figures) << "\nstumps " << m.stumps.size() << "\n";
  for (const LegStump& s : m.stumps)
    out << "stump " << s.feature << ' ' << ShortestText(s.threshold) << ' ' << ShortestText(s.v1) << ' '
        << ShortestText(s.v2) << "\n";
  out << "end\n";
  return out.str();
}

LegModel ParseLegModel(std::string_view text, const std::string& name) {
  LineReader r(text, name);
  LegModel m;
  if (r.Next(std::string(kLegModelMagic)) != "") r.Fail("not a leg model (magic)");
  const int format = r.Number<int>(r.Next("format"), "format");
  if (format != kLegModelFormatVersion)
    r.Fail("field 'format' = " + std::to_string(format) + ": this build reads format " +
           std::to_string(kLegModelFormatVersion));
  const auto names = r.Words(r.Next("features"));
  if (names.empty() || r.Number<int>(names[0], "features") != kLegFeatureCount ||
      names.size() != kLegFeatureCount + 1u)
    r.Fail("field 'features': expected " + std::to_string(kLegFeatureCount) + " features");
  for (int i = 0; i < kLegFeatureCount; ++i)
    if (names[i + 1] != kLegFeatureNames[i])
      r.Fail("field 'features': feature " + std::to_string(i) + " is '" + names[i + 1] + "', this build's is '" +
             std::string(kLegFeatureNames[i]) + "'");
  m.segments.jump_distance_m = r.Number<double>(r.Next("jump_distance_m"), "jump_distance_m");
  m.segments.min_points = r.Number<int>(r.Next("min_points"), "min_points");
  try {
    m.segments.Validate();
  } catch (const std::invalid_argument& e) {
    r.Fail(e.what());
  }
  m.decision_threshold = r.Number<float>(r.Next("decision_threshold"), "decision_threshold");
  m.data = r.Next("data");
  m.options = r.Next("options");
  m.figures = r.Next("figures");
  const long n = r.Number<long>(r.Next("stumps"), "stumps");
  if (n < 1 || n > 100000) r.Fail("field 'stumps' = " + std::to_string(n) + ": outside [1, 100000]");
  for (long i = 0; i < n; ++i) {
    const auto w = r.Words(r.Next("stump"));
    if (w.size() != 4) r.Fail("field 'stump': expected feature threshold v1 v2");
    LegStump s;
    s.feature = r.Number<int>(w[0], "stump.feature");
    if (s.feature < 0 || s.feature >= kLegFeatureCount)
      r.Fail("field 'stump.feature' = " + w[0] + ": outside [0, " + std::to_string(kLegFeatureCount - 1) + "]");
    s.threshold = r.Number<float>(w[1], "stump.threshold");
    s.v1 = r.Number<float>(w[2], "stump.v1");
    s.v2 = r.Number<float>(w[3], "stump.v2");
    m.stumps.push_back(s);
  }
  r.Next("end");
  if (!r.AtEnd()) r.Fail("text after 'end'");
  return m;
}

void SaveLegModel(const std::filesystem::path& path, const LegModel& model) {
  WriteFileAtomically(path, SerializeLegModel(model));
}

LegModel LoadLegModel(const std::filesystem::path& path) {
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const std::exception& e) {
    throw LegModelError(e.what());
  }
  return ParseLegModel(text, path.string());
}

}  // namespace lookout::grid
