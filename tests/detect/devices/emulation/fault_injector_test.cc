#include "detect/devices/emulation/fault_injector.h"

#include <gtest/gtest.h>

#include <memory>

namespace lookout::devices {
namespace {

std::shared_ptr<const FaultSchedule> One(FaultKind kind, FaultDevice device, double delay_s = 0) {
  FaultScheduleOptions o;
  o.faults = {{10, 5, kind, device, delay_s, 42}};
  return std::make_shared<const FaultSchedule>(o);
}

TEST(FaultInjectorTest, OutsideAFaultBytesPassUnchanged) {
  FaultInjector inj(One(FaultKind::kGarbage, FaultDevice::kLaser), FaultDevice::kLaser);
  EXPECT_EQ(inj.Update(1), nullptr);
  EXPECT_EQ(inj.Outgoing(1, "abc\n"), "abc\n");
  FaultInjector none(nullptr, FaultDevice::kPtu);
  EXPECT_EQ(none.Update(12), nullptr);
  EXPECT_EQ(none.Outgoing(12, "* 5\r\n"), "* 5\r\n");
}

TEST(FaultInjectorTest, GarbageGoesBeforeTheBytesAndEachFaultIsCountedOnce) {
  FaultInjector inj(One(FaultKind::kGarbage, FaultDevice::kLaser), FaultDevice::kLaser);
  ASSERT_NE(inj.Update(10.5), nullptr);
  inj.Update(11);
  const std::string out = inj.Outgoing(11, "MD0000\n");
  EXPECT_GE(out.size(), 8u + 7u);
  EXPECT_EQ(out.substr(out.size() - 7), "MD0000\n");
  EXPECT_EQ(inj.injected()[static_cast<size_t>(FaultKind::kGarbage)], 1);
  // Another device's fault does nothing here.
  FaultInjector ptu(One(FaultKind::kGarbage, FaultDevice::kLaser), FaultDevice::kPtu);
  EXPECT_EQ(ptu.Update(11), nullptr);
}

TEST(FaultInjectorTest, PartialCutsTheTail) {
  FaultInjector inj(One(FaultKind::kPartial, FaultDevice::kPtu), FaultDevice::kPtu);
  inj.Update(12);
  for (int i = 0; i < 20; ++i) {
    const std::string out = inj.Outgoing(12, "* 1234\r\n");
    EXPECT_LT(out.size(), 8u);
    EXPECT_EQ(out, std::string("* 1234\r\n").substr(0, out.size()));
  }
}

TEST(FaultInjectorTest, PtuChecksumDamagesEachReplySoTheParserCanTell) {
  FaultInjector inj(One(FaultKind::kChecksum, FaultDevice::kPtu), FaultDevice::kPtu);
  inj.Update(12);
  EXPECT_EQ(inj.Outgoing(12, "* -120\r\n*\r\n"), "* -x20\r\n#\r\n");
  // The laser's sums are the emulator's to damage: bytes pass.
  FaultInjector laser(One(FaultKind::kChecksum, FaultDevice::kLaser), FaultDevice::kLaser);
  laser.Update(12);
  EXPECT_EQ(laser.Outgoing(12, "0Ab\n"), "0Ab\n");
}

TEST(FaultInjectorTest, SlowHoldsBytesBackInOrder) {
  FaultInjector inj(One(FaultKind::kSlow, FaultDevice::kLaser, 0.5), FaultDevice::kLaser);
  inj.Update(14.8);
  EXPECT_EQ(inj.Outgoing(14.8, "a"), "");
  EXPECT_EQ(inj.Due(15.0), "");
  EXPECT_EQ(inj.Update(15.1), nullptr);  // the fault is over; "a" is still late
  EXPECT_EQ(inj.Outgoing(15.1, "b"), "");  // waits behind "a"
  EXPECT_EQ(inj.Due(15.3), "ab");
  EXPECT_EQ(inj.Outgoing(15.4, "c"), "c");
}

}  // namespace
}  // namespace lookout::devices
