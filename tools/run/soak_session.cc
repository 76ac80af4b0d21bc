#include "tools/run/soak_session.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <sstream>
#include <stdexcept>

#include "datasets/simulator.h"
#include "detect/devices/emulation/hokuyo_emulator.h"
#include "detect/devices/emulation/ptu_emulator.h"
#include "detect/devices/ptu_driver.h"
#include "detect/pointing/robot_runtime.h"
#include "tools/run/grid_laser_source.h"
#include "tools/run/robot_config.h"

namespace lookout::run {

using devices::Fault;
using devices::FaultDevice;
using devices::FaultKind;
using devices::FaultSchedule;
using devices::kFaultKindCount;
using Clock = std::chrono::steady_clock;

namespace {

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Simulated time: runs time_scale times faster than real time, except that it never gets
// more than a lead ahead of what a participant has seen: the emulators' threads (always;
// lead: one scan period) and the loop's thread while it is inside a driver call (Enter /
// Leave; lead: loop_lead_s, and its waits are cut into slices of half that, so that it
// looks often), and while it computes (lead: compute_lead_s, a few scan periods: a cycle
// costs what it costs, time_scale times slower than on the robot, but a cycle that the
// scheduler stretches costs at most that). A thread kept off the CPU thus holds time back
// instead of missing its deadlines: the machine's load must not become the devices'
// faults. While the loop computes between calls time runs at compute_scale: 1 (real speed,
// the robot's), the scale, or 0 (paused): SoakOptions::compute_time.
class SoakClock : public devices::DeviceClock {
 public:
  static constexpr int kLoop = 2;  // participants 0, 1: the emulators
  static constexpr int kLaserLink = 0, kPtuLink = 1;  // the links: emulator i -> its driver
  SoakClock(double scale, double emulator_lead_s, double loop_lead_s, double compute_lead_s, double compute_scale,
            double transit_cap_real_s)
      : scale_(scale), lead_{emulator_lead_s, emulator_lead_s, loop_lead_s}, loop_lead_s_(loop_lead_s),
        compute_lead_s_(compute_lead_s), compute_scale_(compute_scale), transit_cap_(std::chrono::duration_cast<Clock::duration>(
                                                                   std::chrono::duration<double>(transit_cap_real_s))) {}
  double Seconds() const {
    std::lock_guard lock(mu_);
    return AdvanceLocked();
  }
  // What participant i reads: the time, and a mark that it has caught up to it.
  double SecondsFor(int i) const {
    std::lock_guard lock(mu_);
    const double t = AdvanceLocked();
    seen_[static_cast<size_t>(i)] = t;
    return t;
  }
  // The drivers' clock (only the loop's thread calls them).
  Clock::time_point Now() const override {
    std::lock_guard lock(mu_);
    const double t = AdvanceLocked();
    seen_[kLoop] = t;
    return Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)));
  }
  Clock::duration RealFor(Clock::duration d) const override {
    const double sim = std::min(std::chrono::duration<double>(d).count(), lead_[kLoop] / 2);
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sim / scale_));
  }
  // The loop's thread enters a driver call / leaves it; returns the time.
  double Enter() {
    std::lock_guard lock(mu_);
    running_ = true;
    const double t = AdvanceLocked();
    seen_[kLoop] = t;
    lead_[kLoop] = loop_lead_s_;
    in_call_ = true;
    return t;
  }
  double Leave() {
    std::lock_guard lock(mu_);
    const double t = AdvanceLocked();
    seen_[kLoop] = t;
    lead_[kLoop] = compute_lead_s_;
    in_call_ = false;
    return t;
  }
  // Bytes on their way (device_clock.h), per link and direction: emulator `link` queued n
  // bytes for its terminal (negative: dropped n unsent) / its driver took n from the line;
  // the driver wrote n to the device / the emulator read n (its replies queued); the
  // driver dropped what was pending. And the emulator's next scan (+inf: none). The "On"
  // names keep these apart from DeviceClock's own per-clock hooks, which they would hide.
  void Sending(int link, std::ptrdiff_t n) { Add(&transit_[static_cast<size_t>(link)].to_driver, n); }
  void ReceivedOn(int link, size_t n) const { Take(&transit_[static_cast<size_t>(link)].to_driver, n); }
  void SentOn(int link, size_t n) const { Add(&transit_[static_cast<size_t>(link)].to_device, static_cast<std::ptrdiff_t>(n)); }
  void Consumed(int link, size_t n) { Take(&transit_[static_cast<size_t>(link)].to_device, n); }
  void DiscardedOn(int link) const {
    std::lock_guard lock(mu_);
    // Open flushes both directions, DiscardInput the input; bytes an emulator has yet to
    // read are not waited for either way (at worst a timeout that is not held back).
    for (Flow* f : {&transit_[static_cast<size_t>(link)].to_driver, &transit_[static_cast<size_t>(link)].to_device})
      f->taken = f->put;
  }
  void NextEvent(int link, double t) {
    std::lock_guard lock(mu_);
    Transit& tr = transit_[static_cast<size_t>(link)];
    if (t != tr.due_s) tr.due_real = Clock::now();
    tr.due_s = t;
  }
  // Inside a driver call the loop's thread lets time run while it waits to retry a sensor.
  void RetryWait(bool waiting) {
    std::lock_guard lock(mu_);
    AdvanceLocked();
    retry_wait_ = waiting;
  }
  void WaitingOn(int link, bool waiting) const {
    std::lock_guard lock(mu_);
    AdvanceLocked();
    wait_link_ = waiting ? link : -1;
    wait_real_start_ = Clock::now();
  }
  double held_back_s() const {
    std::lock_guard lock(mu_);
    return held_back_s_;
  }
  long transits_given_up() const {
    std::lock_guard lock(mu_);
    return transits_given_up_;
  }

 private:
  // Bytes put into one direction of a link and taken out at its other end. The reader may
  // take bytes a moment before their writer has counted them: at worst a flow that stays
  // pending, which a wait gives up after transit_cap_.
  struct Flow {
    int64_t put = 0, taken = 0;
    double since_s = 0;            // simulated time of the oldest byte not yet taken
    Clock::time_point since_real;  // ...in real time
    bool pending() const { return put > taken; }
  };
  struct Transit {
    Flow to_driver, to_device;
    double due_s = std::numeric_limits<double>::infinity();  // the emulator's next scan
    Clock::time_point due_real;
  };
  void Add(Flow* f, std::ptrdiff_t n) const {
    std::lock_guard lock(mu_);
    // Bytes taken beyond those put came from before a discard (flushed, yet delivered):
    // they must not stand for bytes yet to come.
    if (f->put < f->taken) f->taken = f->put;
    if (!f->pending()) {
      f->since_s = AdvanceLocked();
      f->since_real = Clock::now();
    }
    f->put += n;
  }
  void Take(Flow* f, size_t n) const {
    std::lock_guard lock(mu_);
    f->taken += static_cast<int64_t>(n);
  }
  // The latest time a pending flow allows while its reader waits: a loop lead past its
  // oldest byte; a flow pending for longer than transit_cap_ of real time waiting is given
  // up (its bytes count as lost: a terminal closed under them).
  double FlowLimitLocked(Flow& f, Clock::time_point now) const {
    if (!f.pending()) return std::numeric_limits<double>::infinity();
    if (now - std::max(f.since_real, wait_real_start_) > transit_cap_) {
      f.taken = f.put;
      ++transits_given_up_;
      return std::numeric_limits<double>::infinity();
    }
    return f.since_s + lead_[kLoop];
  }
  double AdvanceLocked() const {
    const auto now = Clock::now();
    if (started_) {
      // Inside a driver call time runs only while the driver waits (for bytes, or to retry
      // a sensor): its own computing (parsing a backlog of scans) is the robot computer's,
      // not the device's, and would be the scale times too slow here.
      const bool waiting = in_call_ && (wait_link_ >= 0 || retry_wait_);
      const double rate = !running_ ? 0.0 : waiting ? scale_ : in_call_ ? 0.0 : compute_scale_;
      const double step = std::chrono::duration<double>(now - last_).count() * rate;
      double next = t_ + step;
      for (size_t i = 0; i < seen_.size(); ++i)
        if (active_[i]) next = std::min(next, seen_[i] + lead_[i]);
      // While a driver waits on a link, bytes already on their way in either direction
      // hold time a loop lead past their sending, until their reader has them: the
      // kernel's hand-over and the threads' wake-ups are not the device's delay.
      if (wait_link_ >= 0) {
        Transit& tr = transit_[static_cast<size_t>(wait_link_)];
        next = std::min({next, FlowLimitLocked(tr.to_driver, now), FlowLimitLocked(tr.to_device, now)});
      }
      // An emulator's next scan holds time at its moment until the emulator has queued it
      // (it then names the next one): a sensor keeps its rhythm whatever its thread's
      // scheduling. Not beyond transit_cap_ of real time (an emulator stopped).
      for (const Transit& tr : transit_)
        if (now - tr.due_real <= transit_cap_) next = std::min(next, std::max(tr.due_s, t_));
      next = std::max(t_, next);
      held_back_s_ += t_ + step - next;
      t_ = next;
    }
    started_ = true;
    last_ = now;
    return t_;
  }
  double scale_;
  std::array<double, 3> lead_;
  mutable std::mutex mu_;
  mutable std::array<double, 3> seen_{};
  std::array<bool, 3> active_{true, true, true};
  double loop_lead_s_, compute_lead_s_;
  double compute_scale_;  // simulated seconds per real second while the loop computes
  Clock::duration transit_cap_;
  mutable std::array<Transit, 2> transit_{};
  mutable int wait_link_ = -1;
  bool in_call_ = false, retry_wait_ = false;
  mutable Clock::time_point wait_real_start_{};
  mutable long transits_given_up_ = 0;
  mutable bool started_ = false;
  mutable Clock::time_point last_;
  mutable double t_ = 0;
  mutable double held_back_s_ = 0;
  bool running_ = false;
};

// The drivers' view of the soak's clock: one per link, so that what a line receives and
// drops is counted on its own link.
class LinkClock : public devices::DeviceClock {
 public:
  LinkClock(std::shared_ptr<SoakClock> clock, int link) : clock_(std::move(clock)), link_(link) {}
  Clock::time_point Now() const override { return clock_->Now(); }
  Clock::duration RealFor(Clock::duration d) const override { return clock_->RealFor(d); }
  void Waiting(bool waiting) const override { clock_->WaitingOn(link_, waiting); }
  void Sent(size_t bytes) const override { clock_->SentOn(link_, bytes); }
  void Received(size_t bytes) const override { clock_->ReceivedOn(link_, bytes); }
  void Discarded() const override { clock_->DiscardedOn(link_); }

 private:
  std::shared_ptr<SoakClock> clock_;
  int link_;
};

// A PanUnit that counts the real time spent in the driver's calls (the loop's waits).
class TimedPanUnit : public devices::PanUnit {
 public:
  TimedPanUnit(devices::PtuDriver& ptu, SoakClock& clock, double* waited_s)
      : ptu_(ptu), clock_(clock), waited_s_(waited_s) {}
  bool CommandPan(double pan_rad) override {
    const double a = Begin();
    const bool ok = ptu_.CommandPan(pan_rad);
    End(a);
    return ok;
  }
  std::optional<double> ReadPan() override {
    const double a = Begin();
    auto pan = ptu_.ReadPan();
    End(a);
    return pan;
  }
  double longest_call_s() const { return longest_s_; }
  double pan_speed_rad_s() const override { return ptu_.pan_speed_rad_s(); }
  double pan_acceleration_rad_s2() const override { return ptu_.pan_acceleration_rad_s2(); }
  double pan_base_speed_rad_s() const override { return ptu_.pan_base_speed_rad_s(); }
  void BeginCycle() override { ptu_.BeginCycle(); }
  void EndCycle() override { ptu_.EndCycle(); }

 private:
  double Begin() { return clock_.Enter(); }
  void End(double a) {
    const double s = clock_.Leave() - a;
    *waited_s_ += s;
    longest_s_ = std::max(longest_s_, s);
  }
  devices::PtuDriver& ptu_;
  SoakClock& clock_;
  double* waited_s_;
  double longest_s_ = 0;
};

// The folder of the emulators' links, removed with what is in it.
struct TempFolder {
  std::filesystem::path path;
  TempFolder() {
    static std::atomic<int> counter{0};
    path = std::filesystem::temp_directory_path() /
           ("lookout-soak-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::string Fixed(double v, int digits = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

nlohmann::json PerKind(const std::array<long, kFaultKindCount>& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (FaultKind k : devices::kAllFaultKinds) j[devices::ToString(k)] = counts[static_cast<size_t>(k)];
  return j;
}
nlohmann::json PerKind(const std::array<double, kFaultKindCount>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (FaultKind k : devices::kAllFaultKinds) j[devices::ToString(k)] = values[static_cast<size_t>(k)];
  return j;
}

}  // namespace

long ResidentKiB() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) {
      std::istringstream s(line.substr(6));
      long kb = 0;
      s >> kb;
      return kb;
    }
  }
  return 0;
}

SoakOptions::ComputeTime ParseComputeTime(const std::string& word) {
  for (const auto c : {SoakOptions::ComputeTime::kReal, SoakOptions::ComputeTime::kScaled,
                       SoakOptions::ComputeTime::kPaused})
    if (word == ToString(c)) return c;
  throw std::invalid_argument("soak: compute_time = '" + word + "' is not real, scaled or paused");
}

const char* ToString(SoakOptions::ComputeTime c) {
  switch (c) {
    case SoakOptions::ComputeTime::kReal: return "real";
    case SoakOptions::ComputeTime::kScaled: return "scaled";
    case SoakOptions::ComputeTime::kPaused: return "paused";
  }
  return "?";
}

void SoakOptions::Validate() const {
  auto bad = [](const std::string& field, const std::string& v, const std::string& why) {
    throw std::invalid_argument("soak: " + field + " = " + v + " " + why);
  };
  if (!(std::isfinite(simulated_s) && simulated_s > 0)) bad("simulated_s", Fixed(simulated_s), "must be > 0");
  if (!(std::isfinite(time_scale) && time_scale >= 1 && time_scale <= 1000))
    bad("time_scale", Fixed(time_scale), "must be in [1, 1000]");
  if (laser_cluster < 1 || laser_cluster > 99) bad("laser_cluster", std::to_string(laser_cluster), "must be 1..99");
  if (!(scan_rate_hz > 0 && scan_rate_hz <= 100)) bad("scan_rate_hz", Fixed(scan_rate_hz), "must be in (0, 100]");
  const std::pair<const char*, int> durations[] = {
      {"laser_timeout_ms", laser_timeout_ms}, {"laser_reconnect_interval_ms", laser_reconnect_interval_ms},
      {"ptu_timeout_ms", ptu_timeout_ms}, {"ptu_reconnect_interval_ms", ptu_reconnect_interval_ms}};
  for (const auto& [name, v] : durations)
    if (v < 1) bad(name, std::to_string(v), "must be >= 1");
  if (!(loop_lead_s > 0 && loop_lead_s <= 1)) bad("loop_lead_s", Fixed(loop_lead_s), "must be in (0, 1]");
  if (!(compute_lead_s > 0 && compute_lead_s <= 10)) bad("compute_lead_s", Fixed(compute_lead_s), "must be in (0, 10]");
  if (!(transit_cap_real_s > 0 && transit_cap_real_s <= 10))
    bad("transit_cap_real_s", Fixed(transit_cap_real_s), "must be in (0, 10]");
  if (!(rss_first_s > 0)) bad("rss_first_s", Fixed(rss_first_s), "must be > 0");
  if (!(max_rss_growth >= 0)) bad("max_rss_growth", Fixed(max_rss_growth), "must be >= 0");
  if (!(progress_every_s > 0)) bad("progress_every_s", Fixed(progress_every_s), "must be > 0");
  faults.Validate();
}

nlohmann::json SoakReport::ToJson() const {
  nlohmann::json j;
  j["passed"] = passed();
  j["failures"] = failures;
  j["simulated_s"] = simulated_s;
  j["wall_s"] = wall_s;
  j["time_scale"] = time_scale;
  j["compute_time"] = compute_time;
  j["cycles"] = cycles;
  j["held_back_s"] = held_back_s;
  j["transits_given_up"] = transits_given_up;
  j["scan_period_s"] = scan_period_s;
  j["laser_timeout_s"] = laser_timeout_s;
  j["laser_reconnect_interval_s"] = laser_reconnect_s;
  j["ptu_timeout_s"] = ptu_timeout_s;
  j["ptu_reconnect_interval_s"] = ptu_reconnect_s;
  long laser_total = 0, ptu_total = 0;
  for (long n : laser_faults) laser_total += n;
  for (long n : ptu_faults) ptu_total += n;
  j["faults"] = {{"laser", PerKind(laser_faults)}, {"ptu", PerKind(ptu_faults)},
                 {"laser_total", laser_total}, {"ptu_total", ptu_total},
                 {"checked", faults_checked}, {"recovered", recoveries}, {"unrecovered", unrecovered}};
  j["stall"] = {{"max_s", max_stall_s}, {"bound_s", stall_bound_s}, {"at_s", stall_at_s}, {"after_fault", stall_after}, {"of_which_ptu_s", stall_ptu_s},
                {"max_cycle_gap_s", max_cycle_gap_s}, {"longest_laser_call_s", longest_laser_call_s},
                {"longest_ptu_call_s", longest_ptu_call_s}};
  j["laser_recovery"] = {{"max_s", max_laser_recovery_s}, {"bound_s", laser_recovery_bound_s},
                         {"max_by_kind_s", PerKind(max_laser_recovery_by_kind)}};
  j["ptu_recovery"] = {{"max_s", max_ptu_recovery_s}, {"mean_s", mean_ptu_recovery_s},
                       {"bound_s", ptu_recovery_bound_s},
                       {"max_by_kind_s", PerKind(max_ptu_recovery_by_kind)}};
  j["rss_kib"] = {{"first", rss_first_kb}, {"first_at_s", rss_first_at_s}, {"end", rss_end_kb},
                  {"growth", rss_growth}};
  j["laser"] = {{"scans", laser.scans}, {"checksum_errors", laser.checksum_errors},
                {"malformed", laser.malformed}, {"timeouts", laser.timeouts},
                {"reconnects", laser.reconnects}, {"stale", laser.stale}};
  j["ptu"] = {{"timeouts", ptu_timeouts}, {"reconnects", ptu_reconnects},
              {"failed_cycles", ptu_failed_cycles}, {"budget_skips", ptu_budget_skips}};
  return j;
}

namespace {
// Simulated seconds per real second of the loop's computing (SoakOptions::compute_time).
double ComputeScale(const SoakOptions& o) {
  switch (o.compute_time) {
    case SoakOptions::ComputeTime::kReal: return 1.0;
    case SoakOptions::ComputeTime::kScaled: return o.time_scale;
    case SoakOptions::ComputeTime::kPaused: return 0.0;
  }
  return o.time_scale;
}
}  // namespace

SoakReport RunSoak(const SoakOptions& o, const ProgressCallback& progress) {
  o.Validate();
  const double k = o.time_scale;
  auto clock = std::make_shared<SoakClock>(k, 1.0 / o.scan_rate_hz, o.loop_lead_s, o.compute_lead_s,
                                           ComputeScale(o), o.transit_cap_real_s);
  const auto schedule = std::make_shared<const FaultSchedule>(o.faults);

  SoakReport rep;
  rep.time_scale = k;
  rep.compute_time = ToString(o.compute_time);
  rep.scan_period_s = 1.0 / o.scan_rate_hz;
  rep.laser_timeout_s = o.laser_timeout_ms / 1000.0;
  rep.laser_reconnect_s = o.laser_reconnect_interval_ms / 1000.0;
  rep.ptu_timeout_s = o.ptu_timeout_ms / 1000.0;
  rep.ptu_reconnect_s = o.ptu_reconnect_interval_ms / 1000.0;
  rep.stall_bound_s = rep.scan_period_s + std::max(rep.laser_timeout_s, rep.ptu_timeout_s);
  rep.laser_recovery_bound_s = rep.laser_reconnect_s + rep.scan_period_s;
  rep.ptu_recovery_bound_s = rep.ptu_reconnect_s + rep.scan_period_s;

  // The scenario's scans, made once and replayed in a loop by the emulated sensor (the
  // simulator's 1081 beams over 270 deg are the UTM-30LX's steps one to one).
  datasets::SimulatorOptions so;
  so.scenario = o.scenario;
  so.seed = o.scenario_seed;
  so.laser.rate_hz = o.scan_rate_hz;
  so.Validate();
  auto scans = std::make_shared<std::vector<LaserScan>>();
  {
    datasets::Simulator simulator(so);
    datasets::SimulatedScan s;
    while (simulator.Next(&s)) scans->push_back(std::move(s.scan));
  }
  if (scans->empty()) throw std::runtime_error("soak: the scenario produced no scans");

  const TempFolder folder;
  const double real_period = rep.scan_period_s / k;
  const double poll_s = std::clamp(real_period / 4, 1e-4, 0.002);

  devices::HokuyoEmulatorOptions he;
  he.scan_rate_hz = o.scan_rate_hz;
  he.link_path = (folder.path / "laser").string();
  he.clock = [clock] { return clock->SecondsFor(0); };
  he.sending = [clock](std::ptrdiff_t n) { clock->Sending(SoakClock::kLaserLink, n); };
  he.consumed = [clock](size_t n) { clock->Consumed(SoakClock::kLaserLink, n); };
  he.unplugged = [clock] { clock->DiscardedOn(SoakClock::kLaserLink); };
  he.next_event = [clock](double t) { clock->NextEvent(SoakClock::kLaserLink, t); };
  he.faults = schedule;
  he.poll_interval_s = poll_s;
  const double rate = o.scan_rate_hz;
  he.source = [scans, rate](double t, LaserScan* out) {
    const auto i = static_cast<size_t>(std::floor(std::max(0.0, t) * rate)) % scans->size();
    *out = (*scans)[i];
    return true;
  };
  devices::PtuDriverOptions pd = EmulatedPtu();
  devices::PtuEmulatorOptions pe;
  pe.resolution_arcsec = pd.resolution_arcsec;
  pe.link_path = (folder.path / "ptu").string();
  pe.clock = [clock] { return clock->SecondsFor(1); };
  pe.sending = [clock](std::ptrdiff_t n) { clock->Sending(SoakClock::kPtuLink, n); };
  pe.consumed = [clock](size_t n) { clock->Consumed(SoakClock::kPtuLink, n); };
  pe.unplugged = [clock] { clock->DiscardedOn(SoakClock::kPtuLink); };
  pe.faults = schedule;
  pe.poll_interval_s = poll_s;
  devices::HokuyoEmulator laser_unit(he);
  devices::PtuEmulator ptu_unit(pe);
  const auto wall0 = Clock::now();
  laser_unit.Start();
  ptu_unit.Start();

  devices::HokuyoDriverOptions hd;
  hd.device = he.link_path;
  hd.timeout_ms = o.laser_timeout_ms;
  hd.reconnect_interval_ms = o.laser_reconnect_interval_ms;
  hd.cluster = o.laser_cluster;
  hd.clock = std::make_shared<LinkClock>(clock, SoakClock::kLaserLink);
  devices::HokuyoDriver hokuyo(hd);
  pd.device = pe.link_path;
  pd.timeout_ms = o.ptu_timeout_ms;
  pd.reconnect_interval_ms = o.ptu_reconnect_interval_ms;
  pd.clock = std::make_shared<LinkClock>(clock, SoakClock::kPtuLink);
  devices::PtuDriver ptu(pd);
  clock->Enter();
  try {
    ptu.Connect();
  } catch (const std::exception&) {
    // The loop runs without the unit and keeps trying to reconnect.
  }
  clock->Leave();

  // The loop's waits: simulated seconds in driver calls since the last scan, and that
  // total for the gap that ended with the newest scan.
  double waited_s = 0;
  double gap_wait_s = 0;
  double longest_read_s = 0;
  double ptu_waited_s = 0, gap_ptu_wait_s = 0;
  TimedPanUnit timed_ptu(ptu, *clock, &ptu_waited_s);
  LiveScanOptions lo;
  lo.duration_s = o.simulated_s;
  lo.max_silence_s = 120;  // real seconds (the loop's own waits below advance simulated time)
  lo.retry_pause_s = 0;
  const auto slice = clock->RealFor(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(rep.scan_period_s)));
  const RobotConfig config;
  GridLaserSource laser(config.grid, LiveScans(
                                         [&](LaserScan* s) {
                                           const double a = clock->Enter();
                                           bool ok = hokuyo.ReadScan(s);
                                           // Waiting to reconnect fails at once: let a
                                           // scan period pass before the next try.
                                           if (!ok) clock->RetryWait(true);
                                           while (!ok && clock->Seconds() - a < rep.scan_period_s) {
                                             std::this_thread::sleep_for(slice);
                                             clock->Now();  // seen: time may go on
                                           }
                                           if (!ok) clock->RetryWait(false);
                                           const double call_s = clock->Leave() - a;
                                           waited_s += call_s;
                                           longest_read_s = std::max(longest_read_s, call_s);
                                           if (!ok) return false;
                                           s->laser_pose = Pose2D{};
                                           gap_wait_s = waited_s + ptu_waited_s;
                                           gap_ptu_wait_s = ptu_waited_s;
                                           waited_s = ptu_waited_s = 0;
                                           return true;
                                         },
                                         lo));
  pointing::RuntimeOptions ro = config.runtime;
  ro.camera.pan_min_rad = ptu.StepsToRadians(static_cast<double>(std::min(ptu.pan_min_steps(), ptu.pan_max_steps())));
  ro.camera.pan_max_rad = ptu.StepsToRadians(static_cast<double>(std::max(ptu.pan_min_steps(), ptu.pan_max_steps())));
  pointing::RobotRuntime runtime(ro, laser, nullptr, {}, timed_ptu);

  // Judging, cycle by cycle (nothing per cycle is kept).
  double max_fault_s = o.faults.max_duration_s;
  for (const Fault& f : o.faults.faults) max_fault_s = std::max(max_fault_s, f.duration_s);
  const auto next_start = [&](const Fault& f) {
    if (o.faults.faults.empty()) return f.start_s + o.faults.every_s;
    for (const Fault& g : o.faults.faults)
      if (g.start_s > f.start_s) return g.start_s;
    return std::numeric_limits<double>::infinity();
  };
  const auto describe = [](const Fault& f) {
    return std::string(devices::ToString(f.device)) + " " + devices::ToString(f.kind) + " at " +
           Fixed(f.start_s, 1) + " s for " + Fixed(f.duration_s, 2) + " s";
  };
  std::deque<Fault> pending;  // begun, recovery not seen yet
  double pulled_to = 0;
  double prev_t = -1;
  double next_progress = 0;
  double ptu_recovery_sum = 0;
  long ptu_recovered = 0;
  const double rss_at = std::min(o.rss_first_s, o.simulated_s / 2);
  bool rss_taken = false;
  const auto resolve = [&](const Fault& f, double t) {
    const double r = t - f.end_s();
    const auto kind = static_cast<size_t>(f.kind);
    ++rep.faults_checked;
    if (f.device == FaultDevice::kLaser) {
      rep.max_laser_recovery_s = std::max(rep.max_laser_recovery_s, r);
      rep.max_laser_recovery_by_kind[kind] = std::max(rep.max_laser_recovery_by_kind[kind], r);
    } else {
      rep.max_ptu_recovery_s = std::max(rep.max_ptu_recovery_s, r);
      rep.max_ptu_recovery_by_kind[kind] = std::max(rep.max_ptu_recovery_by_kind[kind], r);
      ptu_recovery_sum += r;
      ++ptu_recovered;
    }
    if (t < next_start(f)) {
      ++rep.recoveries;
    } else if (rep.unrecovered.size() < 20) {
      rep.unrecovered.push_back(describe(f) + ": back only at " + Fixed(t, 2) +
                                " s, after the next fault began");
    }
  };

  const pointing::RuntimeSummary summary = runtime.Run([&](const pointing::CycleRecord& r) {
    const double t = r.t;
    ++rep.cycles;
    for (const Fault& f : schedule->Between(pulled_to, t)) pending.push_back(f);
    pulled_to = t;
    if (prev_t >= 0) {
      bool laser_fault = false;
      for (const Fault& f : schedule->Between(prev_t - max_fault_s - 1, t))
        laser_fault |= f.device == FaultDevice::kLaser && f.start_s < t && f.end_s() > prev_t;
      if (!laser_fault) {
        if (gap_wait_s > rep.max_stall_s) {
          rep.max_stall_s = gap_wait_s;
          rep.stall_ptu_s = gap_ptu_wait_s;
          rep.stall_at_s = t;
          const auto before = schedule->Between(t - o.faults.every_s - max_fault_s - 1, t);
          rep.stall_after = before.empty() ? "none" : describe(before.back());
        }
        rep.max_cycle_gap_s = std::max(rep.max_cycle_gap_s, t - prev_t);
      }
    }
    prev_t = t;
    for (auto it = pending.begin(); it != pending.end();) {
      const bool back = it->end_s() <= t && (it->device == FaultDevice::kLaser || r.ptu_ok);
      if (back) {
        resolve(*it, t);
        it = pending.erase(it);
      } else {
        ++it;
      }
    }
    if (!rss_taken && t >= rss_at) {
      rep.rss_first_kb = ResidentKiB();
      rep.rss_first_at_s = t;
      rss_taken = true;
    }
    if (progress && t >= next_progress) {
      progress({"soak [simulated s]", static_cast<int64_t>(t), static_cast<int64_t>(o.simulated_s)});
      next_progress = t + o.progress_every_s;
    }
  });
  rep.rss_end_kb = ResidentKiB();
  rep.simulated_s = prev_t < 0 ? 0 : prev_t;
  rep.wall_s = Seconds(Clock::now() - wall0);
  rep.laser = hokuyo.stats();
  rep.held_back_s = clock->held_back_s();
  rep.transits_given_up = clock->transits_given_up();
  rep.longest_laser_call_s = longest_read_s;
  rep.longest_ptu_call_s = timed_ptu.longest_call_s();
  rep.ptu_timeouts = ptu.timeouts();
  rep.ptu_reconnects = ptu.reconnects();
  rep.ptu_budget_skips = ptu.budget_skips();
  rep.ptu_failed_cycles = summary.ptu_failures;
  rep.mean_ptu_recovery_s = ptu_recovered ? ptu_recovery_sum / static_cast<double>(ptu_recovered) : 0;
  hokuyo.Close();
  ptu.Close();
  laser_unit.Stop();
  ptu_unit.Stop();
  rep.laser_faults = laser_unit.faults_injected();
  rep.ptu_faults = ptu_unit.faults_injected();
  for (const Fault& f : pending) {
    if (f.end_s() > rep.simulated_s) continue;  // ended too late to be judged
    ++rep.faults_checked;
    if (rep.unrecovered.size() < 20) rep.unrecovered.push_back(describe(f) + ": never back");
  }

  // The criteria.
  if (rep.cycles == 0) rep.failures.push_back("no scan at all");
  if (rep.simulated_s < o.simulated_s - 1)
    rep.failures.push_back("the loop ended at " + Fixed(rep.simulated_s, 1) + " s of " +
                           Fixed(o.simulated_s, 1) + " s (the laser stayed silent)");
  if (rep.max_stall_s > rep.stall_bound_s)
    rep.failures.push_back("the loop waited " + Fixed(rep.max_stall_s) + " s for its devices at " +
                           Fixed(rep.stall_at_s, 1) + " s, beyond one scan period plus the timeout (" +
                           Fixed(rep.stall_bound_s) + " s; " + Fixed(rep.stall_ptu_s) + " s of it in PTU calls; the fault before it: " +
                           rep.stall_after + ")");
  if (rep.max_ptu_recovery_s > rep.ptu_recovery_bound_s)
    rep.failures.push_back("the PTU was back in use " + Fixed(rep.max_ptu_recovery_s) +
                           " s after a fault, beyond one reconnect interval plus one scan period (" +
                           Fixed(rep.ptu_recovery_bound_s) + " s)");
  if (rep.recoveries < rep.faults_checked)
    rep.failures.push_back(std::to_string(rep.faults_checked - rep.recoveries) + " of " +
                           std::to_string(rep.faults_checked) + " faults without recovery before the next one");
  if (rss_taken && rep.rss_first_kb > 0) {
    rep.rss_growth = static_cast<double>(rep.rss_end_kb - rep.rss_first_kb) / static_cast<double>(rep.rss_first_kb);
    if (rep.rss_growth > o.max_rss_growth)
      rep.failures.push_back("resident memory grew " + Fixed(100 * rep.rss_growth, 1) + " % from " +
                             std::to_string(rep.rss_first_kb) + " KiB at " + Fixed(rep.rss_first_at_s, 0) +
                             " s to " + std::to_string(rep.rss_end_kb) + " KiB");
  }
  return rep;
}

}  // namespace lookout::run
