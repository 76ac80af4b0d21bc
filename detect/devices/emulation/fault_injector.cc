#include "detect/devices/emulation/fault_injector.h"

namespace lookout::devices {

FaultInjector::FaultInjector(std::shared_ptr<const FaultSchedule> schedule, FaultDevice device)
    : schedule_(std::move(schedule)), device_(device) {}

const Fault* FaultInjector::Update(double now) {
  if (!schedule_) return nullptr;
  current_ = schedule_->Active(device_, now);
  if (!current_) return nullptr;
  if (current_->start_s != last_start_) {
    last_start_ = current_->start_s;
    rng_.seed(current_->seed);
    injected_[static_cast<size_t>(current_->kind)].fetch_add(1);
  }
  return &*current_;
}

std::string FaultInjector::Outgoing(double now, std::string bytes) {
  if (bytes.empty()) return bytes;
  double due = now;
  if (current_) {
    switch (current_->kind) {
      case FaultKind::kGarbage: {
        // 8..64 bytes of anything, newlines included (they split and merge lines).
        const size_t n = 8 + static_cast<size_t>(rng_() % 57);
        std::string noise(n, '\0');
        for (char& c : noise) c = static_cast<char>(rng_() & 0xFF);
        bytes = noise + bytes;
        break;
      }
      case FaultKind::kPartial:
        bytes.resize(static_cast<size_t>(rng_() % bytes.size()));  // at least the last byte lost
        break;
      case FaultKind::kChecksum:
        if (device_ == FaultDevice::kPtu) {
          // No sums on this protocol: damage one character of each reply so that the
          // driver's parser can tell (a digit becomes 'x', else the marker becomes '#').
          size_t begin = 0;
          while (begin < bytes.size()) {
            size_t nl = bytes.find('\n', begin);
            if (nl == std::string::npos) nl = bytes.size();
            size_t hit = std::string::npos;
            for (size_t i = begin; i < nl; ++i) {
              if (bytes[i] >= '0' && bytes[i] <= '9') { hit = i; break; }
              if ((bytes[i] == '*' || bytes[i] == '!') && hit == std::string::npos) hit = i;
            }
            if (hit != std::string::npos)
              bytes[hit] = (bytes[hit] >= '0' && bytes[hit] <= '9') ? 'x' : '#';
            begin = nl + 1;
          }
        }
        break;
      case FaultKind::kSlow:
        due = now + current_->delay_s;
        break;
      case FaultKind::kSilence:
      case FaultKind::kDisconnect:
        return {};  // the emulator handles these; nothing goes out
    }
  }
  if (due <= now && delayed_.empty()) return bytes;
  delayed_.emplace_back(due, std::move(bytes));
  return Due(now);
}

std::string FaultInjector::Due(double now) {
  std::string out;
  while (!delayed_.empty() && delayed_.front().first <= now) {
    out += delayed_.front().second;
    delayed_.pop_front();
  }
  return out;
}

std::array<long, kFaultKindCount> FaultInjector::injected() const {
  std::array<long, kFaultKindCount> out{};
  for (size_t i = 0; i < out.size(); ++i) out[i] = injected_[i].load();
  return out;
}

}  // namespace lookout::devices
