// The LCM-free parts of the telemetry publisher (core/telemetry/publisher_parts.h). The LCM
// publisher itself, across processes, is tested in tests/telemetry/ (vs_telemetry_tests).
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "telemetry/publisher_parts.h"

namespace vs::telemetry {
namespace {

TEST(TelemetryQueue, FifoRefusesWhenFullAndCountsDrops) {
  BoundedQueue<int> q(3);
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_TRUE(q.try_push(3));
  EXPECT_FALSE(q.try_push(4));
  EXPECT_EQ(q.dropped(), 1);
  int v = 0;
  ASSERT_TRUE(q.try_pop(&v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(q.try_push(5));  // wraps around the ring
  std::vector<int> got;
  while (q.try_pop(&v)) got.push_back(v);
  EXPECT_EQ(got, (std::vector<int>{2, 3, 5}));
  EXPECT_FALSE(q.try_pop(&v));
  EXPECT_EQ(q.size(), 0u);
}

TEST(TelemetryQueue, ManyProducersOneConsumerLoseNothingThatFits) {
  constexpr int kPer = 20000;
  BoundedQueue<std::pair<int, int>> q(1024);
  std::atomic<int> running{2};
  std::vector<std::thread> producers;
  std::vector<int> pushed(2, 0);
  for (int t = 0; t < 2; ++t)
    producers.emplace_back([&, t] {
      for (int i = 0; i < kPer; ++i)
        if (q.try_push({t, i})) ++pushed[t];
      --running;
    });
  std::vector<int> last(2, -1), popped(2, 0);
  std::pair<int, int> item;
  bool in_order = true;
  while (running > 0 || q.size() > 0) {
    while (q.try_pop(&item)) {
      in_order = in_order && item.second > last[item.first];
      last[item.first] = item.second;
      ++popped[item.first];
    }
  }
  for (auto& p : producers) p.join();
  while (q.try_pop(&item)) ++popped[item.first];
  EXPECT_TRUE(in_order);  // each producer's items come out in its order
  EXPECT_EQ(popped, pushed);
  EXPECT_EQ(pushed[0] + pushed[1] + q.dropped(), 2 * kPer);
}

TEST(TelemetryBudget, AdmitsWhilePositiveAndRepaysDebtAtTheRate) {
  StateBudget b(100.0, 200.0, 0.0);  // 100 states/s, burst 200
  EXPECT_TRUE(b.admit(0.0));
  b.spend(250, 0.0);  // an admitted episode may run the balance into debt
  EXPECT_DOUBLE_EQ(b.tokens(0.0), -50.0);
  EXPECT_FALSE(b.admit(0.0));
  EXPECT_FALSE(b.admit(0.4));  // -50 + 40
  EXPECT_TRUE(b.admit(0.6));   // -50 + 60
  EXPECT_DOUBLE_EQ(b.tokens(100.0), 200.0);  // refills only up to the burst
}

TEST(TelemetryBudget, LongRunRateIsTheCapWhateverTheDemand) {
  // Episodes of 37 states wanting to stream every millisecond for 20 s: what is sent must stay
  // within burst + rate * T + one episode (the debt an admitted episode may take).
  const double rate = 200, burst = 400, T = 20;
  StateBudget b(rate, burst, 0.0);
  double sent = 0;
  for (double t = 0; t < T; t += 1e-3)
    if (b.admit(t)) {
      b.spend(37, t);
      sent += 37;
    }
  EXPECT_LE(sent, burst + rate * T + 37);
  EXPECT_GE(sent, rate * T);  // and the budget is used, not wasted
}

TEST(TelemetryBudget, NonPositiveRateMeansNoLimit) {
  StateBudget b(0.0, 0.0, 0.0);
  b.spend(1e9, 0.0);
  EXPECT_TRUE(b.admit(0.0));
}

TEST(TelemetrySelection, RecordedEveryNNone) {
  TelemetryConfig c;
  Episode ep;
  ep.id = 2000;
  ep.record = false;
  c.state = TelemetryConfig::StateMode::recorded;
  EXPECT_FALSE(selected_for_state(c, ep));
  ep.record = true;
  EXPECT_TRUE(selected_for_state(c, ep));
  c.state = TelemetryConfig::StateMode::every_n;
  c.every_n = 1000;
  EXPECT_TRUE(selected_for_state(c, ep));
  ep.id = 2001;
  EXPECT_FALSE(selected_for_state(c, ep));
  c.every_n = 0;  // never divides: nothing (and no division by zero)
  EXPECT_FALSE(selected_for_state(c, ep));
  c.state = TelemetryConfig::StateMode::none;
  ep.record = true;
  EXPECT_FALSE(selected_for_state(c, ep));
}

TEST(TelemetryProgress, EtaFromMeanRate) {
  EXPECT_EQ(eta_s(0, 100, 5.0), -1);
  EXPECT_DOUBLE_EQ(eta_s(25, 100, 5.0), 15.0);  // 5 s per 25 episodes, 75 to go
  EXPECT_DOUBLE_EQ(eta_s(100, 100, 5.0), 0.0);
}

TEST(TelemetryConfigFromSpec, MirrorsEveryField) {
  spec::TelemetrySpec s;
  s.enabled = false;
  s.url = "file:///tmp/x.lcmlog?mode=w";
  s.channel_prefix = "A_";
  s.state = "every_n";
  s.every_n = 7;
  s.max_state_rate_hz = 12.5;
  const TelemetryConfig c = config_from_spec(s);
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.url, s.url);
  EXPECT_EQ(c.channel_prefix, "A_");
  EXPECT_EQ(c.state, TelemetryConfig::StateMode::every_n);
  EXPECT_EQ(c.every_n, 7);
  EXPECT_EQ(c.max_state_rate_hz, 12.5);
  s.state = "none";
  EXPECT_EQ(config_from_spec(s).state, TelemetryConfig::StateMode::none);
  s.state = "recorded";
  EXPECT_EQ(config_from_spec(s).state, TelemetryConfig::StateMode::recorded);
  // The defaults agree.
  const TelemetryConfig d = config_from_spec(spec::TelemetrySpec{});
  EXPECT_EQ(d.url, TelemetryConfig{}.url);
  EXPECT_EQ(d.every_n, TelemetryConfig{}.every_n);
  EXPECT_EQ(d.max_state_rate_hz, TelemetryConfig{}.max_state_rate_hz);
}

}  // namespace
}  // namespace vs::telemetry
