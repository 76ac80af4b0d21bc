#include "detect/devices/ptu_protocol.h"

#include <charconv>
#include <cstdlib>
#include <numbers>

namespace lookout::devices {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\n')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

constexpr double kArcsecPerRadian = 180.0 / std::numbers::pi * 3600.0;

}  // namespace

std::optional<PtuReply> ParsePtuReply(std::string_view line) {
  const size_t at = line.find_first_of("*!");
  if (at == std::string_view::npos) return std::nullopt;
  PtuReply r;
  r.ok = line[at] == '*';
  r.text = std::string(Trim(line.substr(at + 1)));
  return r;
}

std::optional<double> PtuReplyValue(const std::string& text) {
  const size_t sp = text.find_last_of(" \t");
  const std::string token = sp == std::string::npos ? text : text.substr(sp + 1);
  if (token.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size()) return std::nullopt;
  return v;
}

double PtuStepsToRadians(double steps, double arcsec_per_step) {
  return steps * arcsec_per_step / kArcsecPerRadian;
}

double PtuRadiansToSteps(double radians, double arcsec_per_step) {
  return radians * kArcsecPerRadian / arcsec_per_step;
}

}  // namespace lookout::devices
