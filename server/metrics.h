// The server's metrics registry: a count and a latency histogram of finished
// calls by rpc method and gRPC status code, plus gauges (and counters) read
// at scrape time, each a family of one or more labelled series,
// rendered in the Prometheus text exposition format, version 0.0.4
// (https://prometheus.io/docs/instrumenting/exposition_formats/).
//
// Thread-safe: every method may be called from any number of threads at once
// without external synchronization. RecordCall takes one short mutex hold (a
// map lookup and a few additions); RenderPrometheus copies the call series
// under that mutex and formats them outside it, so a scrape never holds up
// calls for longer than the copy.
//
// The families appear in a fixed order: parapath_calls_total, then
// parapath_call_latency_seconds, then the gauges and counters in name order.
// Within a family the series are sorted by (method, code), or by their
// labels, so equal contents render to equal text.

#ifndef PARAPATH_SERVER_METRICS_H_
#define PARAPATH_SERVER_METRICS_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/string_view.h"

namespace parapath {

class Metrics {
 public:
  // Upper bounds (le) of the latency histogram's buckets, in seconds, for
  // calls from 50 us to 10 s; a last bucket, +Inf, catches the rest.
  static constexpr std::array<double, 16> kLatencyBucketBounds = {
      5e-5,   1e-4, 2.5e-4, 5e-4, 1e-3, 2.5e-3, 5e-3, 1e-2,
      2.5e-2, 5e-2, 0.1,    0.25, 0.5,  1,      2.5,  10};

  // A series' labels, in the order they are rendered: {name, value}.
  using Labels = std::vector<std::pair<std::string, std::string>>;

  Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  // Counts one finished call. `method` is the rpc's short name ("PlanPath"),
  // `code` the gRPC status code's name ("OK", "INVALID_ARGUMENT", ...) and
  // `seconds` the call's latency; a negative or NaN latency counts as 0.
  void RecordCall(absl::string_view method, absl::string_view code, double seconds);

  // Adds a gauge `name` whose value is read() at every scrape. read is called
  // without any Metrics lock held, possibly from several scraping threads at
  // once, so it must be thread-safe, should be quick, and may itself use this
  // Metrics object.
  // With `labels`, the series is name{labels} (values escaped); several series
  // of one name make one family (with the help of the first one added).
  // REQUIRES: name is a valid Prometheus metric name ([a-zA-Z_:][a-zA-Z0-9_:]*)
  // and label names valid label names ([a-zA-Z_][a-zA-Z0-9_]*); no series of
  // that name and labels exists, nor a counter of that name; the name is not
  // one of the call families' names (with their _bucket/_sum/_count
  // suffixes); read is non-empty. Names are program constants, so a violation
  // is a bug: it aborts with a message.
  void AddGauge(std::string name, std::string help, std::function<double()> read,
                Labels labels = {});
  // The same for a counter (TYPE counter): read returns a count that never
  // decreases, e.g. evictions so far.
  void AddCounter(std::string name, std::string help, std::function<double()> read,
                  Labels labels = {});

  // The whole exposition in text format 0.0.4; every line ends with '\n'.
  [[nodiscard]] std::string RenderPrometheus() const;

  // The number of calls recorded for (method, code); 0 for a pair never seen.
  [[nodiscard]] uint64_t CallCount(absl::string_view method,
                                   absl::string_view code) const;

 private:
  // One (method, code) series: counts[i] is the calls whose latency fell in
  // bucket i alone (not cumulative); the last entry is the +Inf bucket.
  struct CallSeries {
    std::array<uint64_t, kLatencyBucketBounds.size() + 1> counts{};
    uint64_t count = 0;
    double sum_seconds = 0;
  };
  // method -> code -> series; std::less<> finds by absl::string_view without
  // building strings.
  using CodeMap = std::map<std::string, CallSeries, std::less<>>;
  using CallMap = std::map<std::string, CodeMap, std::less<>>;

  // A gauge or counter series read at scrape time.
  struct Gauge {
    std::string name;
    std::string help;
    std::function<double()> read;
    Labels labels;
    bool counter = false;
  };

  void AddSeries(Gauge gauge);

  mutable std::mutex calls_mu_;
  CallMap calls_;  // GUARDED_BY(calls_mu_)

  // Separate from calls_mu_ so that a gauge's read() may record calls.
  mutable std::mutex gauges_mu_;
  // Sorted by (name, labels). Entries are never removed or changed once
  // added, so a scrape can copy the pointers and read them unlocked.
  std::vector<std::shared_ptr<const Gauge>> gauges_;  // GUARDED_BY(gauges_mu_)
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_METRICS_H_
