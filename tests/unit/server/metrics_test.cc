// Tests of server/metrics.h: the exact Prometheus text (counters, cumulative
// buckets with inclusive bounds, sum and count, gauges, escaping, order), and
// exact totals under concurrent recording.

#include "server/metrics.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr char kCallsHeader[] =
    "# HELP parapath_calls_total Finished calls by rpc method and gRPC status code.\n"
    "# TYPE parapath_calls_total counter\n";
constexpr char kLatencyHeader[] =
    "# HELP parapath_call_latency_seconds Latency of finished calls in seconds, by rpc "
    "method and gRPC status code.\n"
    "# TYPE parapath_call_latency_seconds histogram\n";

// The exposition's lines that start with `prefix`.
std::vector<std::string> LinesStartingWith(const std::string& text,
                                           absl::string_view prefix) {
  std::vector<std::string> lines;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (absl::StartsWith(line, prefix)) lines.emplace_back(line);
  }
  return lines;
}

TEST(Metrics, EmptyRegistryRendersFamilyHeadersOnly) {
  Metrics metrics;
  EXPECT_EQ(metrics.RenderPrometheus(), absl::StrCat(kCallsHeader, kLatencyHeader));
}

TEST(Metrics, RendersCounterCumulativeBucketsSumAndCount) {
  Metrics metrics;
  // Latencies that are exact binary fractions, so the sum is exact.
  metrics.RecordCall("PlanPath", "OK", 0x1p-15);  // 3.05e-5: le 5e-05.
  metrics.RecordCall("PlanPath", "OK", 0.0625);   // le 0.1.
  metrics.RecordCall("PlanPath", "OK", 0.25);     // le 0.25: bounds are inclusive.
  metrics.RecordCall("PlanPath", "OK", 20);       // Past 10 s: +Inf only.
  metrics.AddGauge("parapath_scenes_stored", "Scenes in the store.", [] { return 3; });

  const std::string expected = absl::StrCat(
      kCallsHeader,
      "parapath_calls_total{method=\"PlanPath\",code=\"OK\"} 4\n",  //
      kLatencyHeader,
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"5e-05\"}"
      " "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0."
      "0001\"} "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0."
      "00025\"} "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0."
      "0005\"} "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.001\"}"
      " "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0."
      "0025\"} "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.005\"}"
      " "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.01\"} "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.025\"}"
      " "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.05\"} "
      "1\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.1\"} "
      "2\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.25\"} "
      "3\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"0.5\"} "
      "3\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"1\"} 3\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"2.5\"} "
      "3\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"10\"} "
      "3\n"
      "parapath_call_latency_seconds_bucket{method=\"PlanPath\",code=\"OK\",le=\"+Inf\"} "
      "4\n"
      "parapath_call_latency_seconds_sum{method=\"PlanPath\",code=\"OK\"} "
      "20.312530517578125\n"
      "parapath_call_latency_seconds_count{method=\"PlanPath\",code=\"OK\"} 4\n"
      "# HELP parapath_scenes_stored Scenes in the store.\n"
      "# TYPE parapath_scenes_stored gauge\n"
      "parapath_scenes_stored 3\n");
  EXPECT_EQ(metrics.RenderPrometheus(), expected);
}

TEST(Metrics, EachBucketBoundIsInclusive) {
  const auto& bounds = Metrics::kLatencyBucketBounds;
  for (size_t i = 0; i < bounds.size(); ++i) {
    SCOPED_TRACE(absl::StrCat("bound ", bounds[i]));
    Metrics metrics;
    metrics.RecordCall("M", "OK", bounds[i]);
    metrics.RecordCall("M", "OK", std::nextafter(bounds[i], 1e9));  // Just above.
    const std::vector<std::string> buckets = LinesStartingWith(
        metrics.RenderPrometheus(), "parapath_call_latency_seconds_bucket");
    ASSERT_EQ(buckets.size(), bounds.size() + 1);
    for (size_t j = 0; j < buckets.size(); ++j) {
      const int expected = j < i ? 0 : (j == i ? 1 : 2);
      EXPECT_TRUE(absl::EndsWith(buckets[j], absl::StrCat("} ", expected))) << buckets[j];
    }
  }
}

TEST(Metrics, SeriesAreSortedByMethodThenCodeWhateverTheRecordingOrder) {
  const std::vector<std::pair<std::string, std::string>> calls = {
      {"PutScene", "OK"},
      {"PlanPath", "OK"},
      {"PlanPath", "DEADLINE_EXCEEDED"},
      {"ComputeCps", "INVALID_ARGUMENT"},
      {"PlanPath", "OK"}};
  Metrics forward;
  Metrics backward;
  for (const auto& [method, code] : calls) forward.RecordCall(method, code, 0.001);
  for (auto it = calls.rbegin(); it != calls.rend(); ++it) {
    backward.RecordCall(it->first, it->second, 0.001);
  }
  const std::string text = forward.RenderPrometheus();
  EXPECT_EQ(text, backward.RenderPrometheus());
  EXPECT_EQ(text, forward.RenderPrometheus());  // Rendering changes nothing.
  EXPECT_EQ(LinesStartingWith(text, "parapath_calls_total"),
            (std::vector<std::string>{
                "parapath_calls_total{method=\"ComputeCps\",code=\"INVALID_ARGUMENT\"} 1",
                "parapath_calls_total{method=\"PlanPath\",code=\"DEADLINE_EXCEEDED\"} 1",
                "parapath_calls_total{method=\"PlanPath\",code=\"OK\"} 2",
                "parapath_calls_total{method=\"PutScene\",code=\"OK\"} 1"}));
  EXPECT_EQ(
      LinesStartingWith(text, "parapath_call_latency_seconds_count"),
      (std::vector<std::string>{
          "parapath_call_latency_seconds_count{method=\"ComputeCps\",code=\"INVALID_"
          "ARGUMENT\"} 1",
          "parapath_call_latency_seconds_count{method=\"PlanPath\",code=\"DEADLINE_"
          "EXCEEDED\"} 1",
          "parapath_call_latency_seconds_count{method=\"PlanPath\",code=\"OK\"} 2",
          "parapath_call_latency_seconds_count{method=\"PutScene\",code=\"OK\"} 1"}));
}

TEST(Metrics, EscapesBackslashQuoteAndNewlineInLabelValues) {
  Metrics metrics;
  metrics.RecordCall("a\\b\"c\nd", "{x=\"y\"}", 0.5);
  EXPECT_EQ(LinesStartingWith(metrics.RenderPrometheus(), "parapath_calls_total{"),
            (std::vector<std::string>{
                R"(parapath_calls_total{method="a\\b\"c\nd",code="{x=\"y\"}"} 1)"}));
}

TEST(Metrics, GaugesAreReadAtEachScrapeInNameOrder) {
  Metrics metrics;
  std::atomic<int> depth{0};
  metrics.AddGauge("parapath_mapper_queue_depth",
                   "Tasks waiting.\nFor the pool's\\workers.",
                   [&depth] { return depth.load(); });
  metrics.AddGauge("parapath_b_special", "Special values.",
                   [] { return std::numeric_limits<double>::quiet_NaN(); });
  metrics.AddGauge("parapath_a_bytes", "Bytes.", [] { return 268435456.0; });
  metrics.AddGauge("parapath_c_small", "Small.", [] { return -0.0001; });

  const std::string gauges_then =
      "# HELP parapath_a_bytes Bytes.\n"
      "# TYPE parapath_a_bytes gauge\n"
      "parapath_a_bytes 2.68435456e+08\n"
      "# HELP parapath_b_special Special values.\n"
      "# TYPE parapath_b_special gauge\n"
      "parapath_b_special NaN\n"
      "# HELP parapath_c_small Small.\n"
      "# TYPE parapath_c_small gauge\n"
      "parapath_c_small -0.0001\n"
      "# HELP parapath_mapper_queue_depth Tasks waiting.\\nFor the pool's\\\\workers.\n"
      "# TYPE parapath_mapper_queue_depth gauge\n";
  EXPECT_EQ(metrics.RenderPrometheus(),
            absl::StrCat(kCallsHeader, kLatencyHeader, gauges_then,
                         "parapath_mapper_queue_depth 0\n"));
  depth = 17;
  EXPECT_EQ(metrics.RenderPrometheus(),
            absl::StrCat(kCallsHeader, kLatencyHeader, gauges_then,
                         "parapath_mapper_queue_depth 17\n"));
}

// Series of one name with different labels make one family, sorted by their
// labels, under the help and type of the first; counters say TYPE counter;
// label values are escaped.
TEST(Metrics, LabelledSeriesShareAFamilyAndCountersAreCounters) {
  Metrics metrics;
  metrics.AddGauge("parapath_store_bytes", "Bytes by kind.", [] { return 30.0; },
                   {{"kind", "3d"}});
  metrics.AddGauge("parapath_store_bytes", "Ignored.", [] { return 20.0; },
                   {{"kind", "2d"}});
  metrics.AddCounter("parapath_store_evictions_total", "Evictions by kind.",
                     [] { return 4.0; }, {{"kind", "2d"}});
  metrics.AddGauge("parapath_build_info", "Build.", [] { return 1.0; },
                   {{"version", "0.1.0"}, {"commit", "a\"b"}});
  EXPECT_EQ(metrics.RenderPrometheus(),
            absl::StrCat(kCallsHeader, kLatencyHeader,
                         "# HELP parapath_build_info Build.\n"
                         "# TYPE parapath_build_info gauge\n"
                         "parapath_build_info{version=\"0.1.0\",commit=\"a\\\"b\"} 1\n"
                         "# HELP parapath_store_bytes Bytes by kind.\n"
                         "# TYPE parapath_store_bytes gauge\n"
                         "parapath_store_bytes{kind=\"2d\"} 20\n"
                         "parapath_store_bytes{kind=\"3d\"} 30\n"
                         "# HELP parapath_store_evictions_total Evictions by kind.\n"
                         "# TYPE parapath_store_evictions_total counter\n"
                         "parapath_store_evictions_total{kind=\"2d\"} 4\n"));
}

TEST(Metrics, InfiniteGaugesUseThePrometheusSpelling) {
  Metrics metrics;
  metrics.AddGauge("up", "Up.", [] { return std::numeric_limits<double>::infinity(); });
  metrics.AddGauge("down", "Down.",
                   [] { return -std::numeric_limits<double>::infinity(); });
  const std::string text = metrics.RenderPrometheus();
  EXPECT_EQ(LinesStartingWith(text, "up "), (std::vector<std::string>{"up +Inf"}));
  EXPECT_EQ(LinesStartingWith(text, "down "), (std::vector<std::string>{"down -Inf"}));
}

TEST(Metrics, NegativeAndNanLatenciesCountAsZero) {
  Metrics metrics;
  metrics.RecordCall("PlanPath", "OK", -1.0);
  metrics.RecordCall("PlanPath", "OK", std::numeric_limits<double>::quiet_NaN());
  const std::string text = metrics.RenderPrometheus();
  EXPECT_EQ(LinesStartingWith(text,
                              "parapath_call_latency_seconds_bucket{method=\"PlanPath\","
                              "code=\"OK\",le=\"5e-05\"}"),
            (std::vector<std::string>{"parapath_call_latency_seconds_bucket{method="
                                      "\"PlanPath\",code=\"OK\",le=\"5e-05\"} 2"}));
  EXPECT_EQ(LinesStartingWith(text, "parapath_call_latency_seconds_sum"),
            (std::vector<std::string>{
                "parapath_call_latency_seconds_sum{method=\"PlanPath\",code=\"OK\"} 0"}));
}

TEST(Metrics, CallCountByMethodAndCode) {
  Metrics metrics;
  metrics.RecordCall("PlanPath", "OK", 0.1);
  metrics.RecordCall("PlanPath", "OK", 0.2);
  metrics.RecordCall("PlanPath", "NOT_FOUND", 0.1);
  EXPECT_EQ(metrics.CallCount("PlanPath", "OK"), 2u);
  EXPECT_EQ(metrics.CallCount("PlanPath", "NOT_FOUND"), 1u);
  EXPECT_EQ(metrics.CallCount("PlanPath", "INTERNAL"), 0u);
  EXPECT_EQ(metrics.CallCount("PutScene", "OK"), 0u);
}

TEST(Metrics, ConcurrentRecordCallsSumExactly) {
  constexpr int kThreads = 8;
  constexpr int kCallsPerThread = 10'000;
  Metrics metrics;
  // A gauge that records a call while being read: no lock is held then.
  metrics.AddGauge("parapath_reentrant", "Records while read.", [&metrics] {
    metrics.RecordCall("Scrape", "OK", 0);
    return 1.0;
  });
  std::atomic<bool> done{false};
  std::thread scraper([&] {
    while (!done) EXPECT_FALSE(metrics.RenderPrometheus().empty());
  });
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&metrics, t] {
      for (int i = 0; i < kCallsPerThread; ++i) {
        // 0.25 and 0.5 are exact, so the sums are exact in any order.
        metrics.RecordCall("PlanPath", i % 2 == 0 ? "OK" : "CANCELLED", 0.25);
        metrics.RecordCall(absl::StrCat("Method", t), "OK", 0.5);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  done = true;
  scraper.join();

  const uint64_t total = uint64_t{kThreads} * kCallsPerThread;
  EXPECT_EQ(metrics.CallCount("PlanPath", "OK"), total / 2);
  EXPECT_EQ(metrics.CallCount("PlanPath", "CANCELLED"), total / 2);
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(metrics.CallCount(absl::StrCat("Method", t), "OK"),
              static_cast<uint64_t>(kCallsPerThread));
  }
  const std::string text = metrics.RenderPrometheus();
  EXPECT_EQ(
      LinesStartingWith(text, "parapath_call_latency_seconds_sum{method=\"PlanPath\""),
      (std::vector<std::string>{
          "parapath_call_latency_seconds_sum{method=\"PlanPath\",code=\"CANCELLED\"} "
          "10000",
          "parapath_call_latency_seconds_sum{method=\"PlanPath\",code=\"OK\"} 10000"}));
  EXPECT_EQ(LinesStartingWith(text,
                              "parapath_call_latency_seconds_bucket{method=\"PlanPath\","
                              "code=\"OK\",le=\"+Inf\"}"),
            (std::vector<std::string>{
                "parapath_call_latency_seconds_bucket{method=\"PlanPath\","
                "code=\"OK\",le=\"+Inf\"} 40000"}));
}

using MetricsDeathTest = ::testing::Test;

TEST(MetricsDeathTest, AddGaugeRejectsBadNamesAndDuplicates) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const auto one = [] { return 1.0; };
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("9lives", "h", one);
      },
      "not a valid metric name");
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("has-dash", "h", one);
      },
      "not a valid metric name");
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("parapath_call_latency_seconds_count", "h", one);
      },
      "the name of a call metric");
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("g", "h", one);
        m.AddGauge("g", "h", one);
      },
      "a series of that name and labels exists");
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("g", "h", one, {{"kind", "2d"}});
        m.AddGauge("g", "h", one, {{"kind", "2d"}});
      },
      "a series of that name and labels exists");
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("g", "h", one, {{"kind", "2d"}});
        m.AddCounter("g", "h", one, {{"kind", "3d"}});
      },
      "a gauge and a counter of that name");
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("g", "h", one, {{"bad-label", "x"}});
      },
      "not a valid label name: bad-label");
  EXPECT_DEATH(
      {
        Metrics m;
        m.AddGauge("g", "h", nullptr);
      },
      "empty read function");
}

}  // namespace
}  // namespace parapath
