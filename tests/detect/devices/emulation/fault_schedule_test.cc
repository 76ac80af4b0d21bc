#include "detect/devices/emulation/fault_schedule.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <utility>

namespace lookout::devices {
namespace {

TEST(FaultScheduleTest, DrawnScheduleIsDeterministicAndEveryRoundHasEveryKindOnEveryDevice) {
  FaultScheduleOptions o;
  o.seed = 7;
  const FaultSchedule a(o), b(o);
  const auto fa = a.Between(0, 5 + 48 * 5);
  const auto fb = b.Between(0, 5 + 48 * 5);
  ASSERT_EQ(fa.size(), 48u);  // four rounds of 6 kinds x 2 devices
  for (size_t i = 0; i < fa.size(); ++i) {
    EXPECT_EQ(fa[i].start_s, 5 + 5.0 * static_cast<double>(i));
    EXPECT_EQ(fa[i].start_s, fb[i].start_s);
    EXPECT_EQ(fa[i].duration_s, fb[i].duration_s);
    EXPECT_EQ(fa[i].kind, fb[i].kind);
    EXPECT_EQ(fa[i].device, fb[i].device);
    EXPECT_EQ(fa[i].seed, fb[i].seed);
    EXPECT_GE(fa[i].duration_s, o.min_duration_s);
    EXPECT_LE(fa[i].duration_s, o.max_duration_s);
    if (fa[i].kind == FaultKind::kSlow) {
      EXPECT_GE(fa[i].delay_s, o.min_delay_s);
      EXPECT_LE(fa[i].delay_s, o.max_delay_s);
    }
  }
  for (size_t round = 0; round < 4; ++round) {
    std::set<std::pair<int, int>> seen;
    for (size_t i = round * 12; i < round * 12 + 12; ++i)
      seen.insert({static_cast<int>(fa[i].kind), static_cast<int>(fa[i].device)});
    EXPECT_EQ(seen.size(), 12u) << "round " << round;
  }
  // The same fault whatever is asked first (a pure function of seed and index).
  const auto late = a.Between(5 + 40 * 5, 5 + 41 * 5);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].kind, fa[40].kind);
  EXPECT_EQ(late[0].duration_s, fa[40].duration_s);
  // Another seed, another schedule.
  o.seed = 8;
  const auto fc = FaultSchedule(o).Between(0, 5 + 48 * 5);
  int same = 0;
  for (size_t i = 0; i < fc.size(); ++i)
    same += fc[i].kind == fa[i].kind && fc[i].device == fa[i].device;
  EXPECT_LT(same, 24);
}

TEST(FaultScheduleTest, ActiveIsTheFaultOnItsDeviceDuringItsTime) {
  FaultScheduleOptions o;
  const FaultSchedule s(o);
  for (const Fault& f : s.Between(0, 200)) {
    const FaultDevice other = f.device == FaultDevice::kLaser ? FaultDevice::kPtu : FaultDevice::kLaser;
    const auto on = s.Active(f.device, f.start_s + f.duration_s / 2);
    ASSERT_TRUE(on);
    EXPECT_EQ(on->kind, f.kind);
    EXPECT_EQ(on->start_s, f.start_s);
    EXPECT_TRUE(s.Active(f.device, f.start_s));
    EXPECT_FALSE(s.Active(f.device, f.end_s()));
    EXPECT_FALSE(s.Active(other, f.start_s + f.duration_s / 2));
  }
  EXPECT_FALSE(s.Active(FaultDevice::kLaser, 1.0));  // before first_s
  EXPECT_TRUE(s.MayInject(FaultKind::kDisconnect, FaultDevice::kPtu));
}

TEST(FaultScheduleTest, AnExplicitScheduleIsUsedAsGiven) {
  FaultScheduleOptions o;
  o.faults = {{1, 0.5, FaultKind::kGarbage, FaultDevice::kPtu},
              {1.2, 1, FaultKind::kSlow, FaultDevice::kLaser, 0.3}};
  const FaultSchedule s(o);
  EXPECT_EQ(s.Between(0, 100).size(), 2u);
  EXPECT_EQ(s.Active(FaultDevice::kPtu, 1.2)->kind, FaultKind::kGarbage);
  EXPECT_EQ(s.Active(FaultDevice::kLaser, 2.0)->delay_s, 0.3);
  EXPECT_FALSE(s.Active(FaultDevice::kPtu, 1.6));
  EXPECT_FALSE(s.MayInject(FaultKind::kDisconnect, FaultDevice::kPtu));
  EXPECT_TRUE(s.MayInject(FaultKind::kSlow, FaultDevice::kLaser));
}

TEST(FaultScheduleTest, ValidateNamesTheFieldAndTheValue) {
  auto message = [](const FaultScheduleOptions& o) {
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  FaultScheduleOptions o;
  o.max_duration_s = 5;  // = every_s: faults would overlap
  EXPECT_NE(message(o).find("max_duration_s = 5"), std::string::npos) << message(o);
  o = {};
  o.kinds.clear();
  EXPECT_NE(message(o).find("kinds"), std::string::npos);
  o = {};
  o.every_s = 0;
  EXPECT_NE(message(o).find("every_s = 0"), std::string::npos);
  o = {};
  o.faults = {{1, 2, FaultKind::kSilence, FaultDevice::kLaser}, {2, 1, FaultKind::kSlow, FaultDevice::kLaser}};
  EXPECT_NE(message(o).find("faults[1].start_s"), std::string::npos) << message(o);
  EXPECT_EQ(ParseFaultKind("checksum"), FaultKind::kChecksum);
  EXPECT_STREQ(ToString(FaultKind::kPartial), "partial");
  EXPECT_THROW(ParseFaultKind("noise"), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::devices
