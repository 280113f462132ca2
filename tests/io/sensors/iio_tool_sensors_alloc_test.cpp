// IioToolSensors::read() runs in the real-time cycle: it must not touch the heap. This binary
// replaces the global operator new/delete with counting versions (hence its own executable).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>

#include "contourd/io/iio_tool_sensors.hpp"
#include "sysfs_tree.hpp"

namespace heap = contourd::fakes::heap;

namespace contourd::io {
namespace {

TEST(AllocationCounter, CountsAnAllocation) {
  heap::counting = true;  // this thread, for the whole test: deltas are compared
  // The counter must be able to see an allocation, or the zero below would prove nothing.
  const std::size_t before = heap::bytes;
  auto text = std::make_unique<std::string>(100, 'x');
  EXPECT_GE(heap::bytes - before, 100u);
}

TEST(IioToolSensors, ThousandReadsAllocateNothing) {
  heap::counting = true;  // this thread, for the whole test: deltas are compared
  fakes::SysfsTree tree;
  tree.add_device(0, "ads1015");
  tree.set_scale(0, "0.5");
  for (unsigned k = 0; k < 3; ++k) tree.set_raw(0, k, 2000);

  IioSensorOptions c;
  c.sysfs_root = tree.root();
  c.device = "ads1015";
  for (IioChannelOptions* ch : {&c.dz, &c.theta_x, &c.theta_y}) {
    ch->calibration = {IioCalibrationPoint{0.0, -10.0}, IioCalibrationPoint{2000.0, 10.0}};
  }
  c.dz.index = 0;
  c.theta_x.index = 1;
  c.theta_y.index = 2;
  util::Result<std::unique_ptr<IioToolSensors>> opened = IioToolSensors::open(c);
  ASSERT_TRUE(opened.ok()) << opened.error();
  const std::unique_ptr<IioToolSensors> device = opened.take();
  IioToolSensors& sensors = *device;

  double sum_dz_mm = 0.0;
  unsigned faults = 0;
  const std::size_t bytes_before = heap::bytes;
  const std::size_t count_before = heap::allocations;
  for (int i = 0; i < 1000; ++i) {
    const SensorRead r = sensors.read();
    faults += r.fault != SensorFault::none ? 1u : 0u;
    sum_dz_mm += r.reading.dz_mm;
  }
  const std::size_t bytes = heap::bytes - bytes_before;
  const std::size_t count = heap::allocations - count_before;

  EXPECT_EQ(bytes, 0u);
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(faults, 0u);
  EXPECT_DOUBLE_EQ(sum_dz_mm, 1000 * 0.0);  // 1000 mV is the middle of -10..10: 0 mm

  // The fault paths run in the cycle too.
  tree.write(fakes::SysfsTree::raw_file(0, 1), "garbage\n");
  std::size_t before = heap::bytes;
  for (int i = 0; i < 1000; ++i)
    faults += sensors.read().fault == SensorFault::unparsable ? 1u : 0u;
  EXPECT_EQ(heap::bytes - before, 0u) << "unparsable path";

  tree.remove(fakes::SysfsTree::raw_file(0, 1));
  before = heap::bytes;
  for (int i = 0; i < 1000; ++i)
    faults += sensors.read().fault == SensorFault::unreadable ? 1u : 0u;
  EXPECT_EQ(heap::bytes - before, 0u) << "unreadable path";
  EXPECT_EQ(faults, 2000u);
}

}  // namespace
}  // namespace contourd::io
