// The fan-out queue of `run --modes` (src/app/measurement_fanout.hpp): batches, order, close,
// capacity and abandon.
#include "measurement_fanout.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <variant>
#include <vector>

namespace fire_livwo::app {
namespace {

MeasurementQueue::Item imu_at(double t) {
  ImuSample s;
  s.t = t;
  return std::make_shared<const Measurement>(s);
}

double stamp(const MeasurementQueue::Item& m) { return std::get<ImuSample>(*m).t; }

TEST(MeasurementQueue, HandsOverBatchesInPushOrderAndTheRestAtClose) {
  MeasurementQueue q(16, 4);
  for (int i = 0; i < 10; ++i) q.push(imu_at(i));
  std::deque<MeasurementQueue::Item> got;
  ASSERT_TRUE(q.pop_all(got));  // 10 wait, at least one batch: all of them at once
  ASSERT_EQ(got.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(stamp(got[static_cast<std::size_t>(i)]), i);
  q.push(imu_at(10));
  q.push(imu_at(11));
  q.close();  // fewer than a batch: close hands them over
  ASSERT_TRUE(q.pop_all(got));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(stamp(got[0]), 10.0);
  EXPECT_EQ(stamp(got[1]), 11.0);
  EXPECT_FALSE(q.pop_all(got));
  EXPECT_TRUE(got.empty());
}

TEST(MeasurementQueue, ConsumerThreadReceivesEveryItemOnce) {
  MeasurementQueue q(8, 3);  // capacity below the stream: the producer waits for the consumer
  std::vector<double> seen;
  std::thread consumer([&] {
    std::deque<MeasurementQueue::Item> batch;
    while (q.pop_all(batch)) {
      EXPECT_LE(batch.size(), 8u);
      for (const auto& m : batch) seen.push_back(stamp(m));
    }
  });
  for (int i = 0; i < 1000; ++i) q.push(imu_at(i));
  q.close();
  consumer.join();
  ASSERT_EQ(seen.size(), 1000u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(MeasurementQueue, AbandonReleasesABlockedProducerAndDropsLaterItems) {
  MeasurementQueue q(2, 2);
  std::thread producer([&] {
    for (int i = 0; i < 5; ++i) q.push(imu_at(i));  // blocks at the third until abandoned
  });
  std::deque<MeasurementQueue::Item> got;
  ASSERT_TRUE(q.pop_all(got));
  EXPECT_GE(got.size(), 2u);
  q.abandon();
  producer.join();  // would hang if abandon did not release it
  q.close();
  EXPECT_FALSE(q.pop_all(got));
}

TEST(MeasurementQueue, BatchIsClampedToTheCapacity) {
  MeasurementQueue q(3, 100);  // a batch larger than the queue would never be reached
  for (int i = 0; i < 3; ++i) q.push(imu_at(i));
  std::deque<MeasurementQueue::Item> got;
  ASSERT_TRUE(q.pop_all(got));
  EXPECT_EQ(got.size(), 3u);
}

TEST(MeasurementQueue, TheSameMeasurementIsSharedNotCopied) {
  MeasurementQueue a(4, 1), b(4, 1);
  const MeasurementQueue::Item m = imu_at(1.5);
  a.push(m);
  b.push(m);
  std::deque<MeasurementQueue::Item> ga, gb;
  ASSERT_TRUE(a.pop_all(ga));
  ASSERT_TRUE(b.pop_all(gb));
  EXPECT_EQ(ga.front().get(), gb.front().get());
}

}  // namespace
}  // namespace fire_livwo::app
