#include "server/metrics.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"

namespace parapath {
namespace {

constexpr absl::string_view kCallsName = "parapath_calls_total";
constexpr absl::string_view kCallsHelp =
    "Finished calls by rpc method and gRPC status code.";
constexpr absl::string_view kLatencyName = "parapath_call_latency_seconds";
constexpr absl::string_view kLatencyHelp =
    "Latency of finished calls in seconds, by rpc method and gRPC status code.";

// A sample or le value as the Prometheus Go client writes it (Go's
// strconv.FormatFloat(v, 'g', -1, 64)): the shortest digits that read back to
// the same double, in exponent form when the exponent is below -4 or at least
// 6 ("5e-05", "0.0001", "0.25", "10", "2.68435456e+08"); NaN, +Inf and -Inf
// spelled so. The same text as other exporters keeps le labels comparable.
std::string FormatValue(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  char buffer[64];
  char* const last = buffer + sizeof(buffer);
  // Shortest round trip in scientific form, "d.ddde+XX": gives the exponent.
  const auto sci = std::to_chars(buffer, last, value, std::chars_format::scientific);
  const char* const e = std::find(buffer, sci.ptr, 'e');
  int exponent = 0;
  std::from_chars(e + 1 + (e[1] == '+' ? 1 : 0), sci.ptr, exponent);
  if (exponent < -4 || exponent >= 6) return std::string(buffer, sci.ptr);
  const auto fixed = std::to_chars(buffer, last, value, std::chars_format::fixed);
  return std::string(buffer, fixed.ptr);
}

// A label value inside double quotes: backslash, double quote and line feed
// become \\, \" and \n.
void AppendLabelValue(std::string& out, absl::string_view value) {
  for (const char c : value) {
    switch (c) {
      case '\\':
        out += "\\\\";
        break;
      case '"':
        out += "\\\"";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        out += c;
    }
  }
}

// A HELP docstring: backslash and line feed become \\ and \n.
void AppendHelp(std::string& out, absl::string_view help) {
  for (const char c : help) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
}

void AppendFamilyHeader(std::string& out, absl::string_view name, absl::string_view help,
                        absl::string_view type) {
  absl::StrAppend(&out, "# HELP ", name, " ");
  AppendHelp(out, help);
  absl::StrAppend(&out, "\n# TYPE ", name, " ", type, "\n");
}

// `{method="...",code="..."` without the closing brace, so a caller can add
// more labels (le) before closing it.
void AppendCallLabels(std::string& out, absl::string_view method,
                      absl::string_view code) {
  out += "{method=\"";
  AppendLabelValue(out, method);
  out += "\",code=\"";
  AppendLabelValue(out, code);
  out += '"';
}

bool IsValidMetricName(absl::string_view name) {
  if (name.empty()) return false;
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool letter =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
    const bool digit = c >= '0' && c <= '9';
    if (!letter && !(digit && i > 0)) return false;
  }
  return true;
}

bool IsCallFamilyName(absl::string_view name) {
  if (name == kCallsName) return true;
  for (const absl::string_view suffix : {"", "_bucket", "_sum", "_count"}) {
    if (name == absl::StrCat(kLatencyName, suffix)) return true;
  }
  return false;
}

[[noreturn]] void GaugeBug(absl::string_view name, absl::string_view why) {
  std::fprintf(stderr, "parapath::Metrics::AddGauge(\"%.*s\"): %.*s\n",
               static_cast<int>(name.size()), name.data(), static_cast<int>(why.size()),
               why.data());
  std::abort();
}

}  // namespace

Metrics::Metrics() = default;

void Metrics::RecordCall(absl::string_view method, absl::string_view code,
                         double seconds) {
  if (!(seconds >= 0)) seconds = 0;  // Negative or NaN.
  // The first bound >= seconds: a bucket's le is inclusive.
  const size_t bucket =
      static_cast<size_t>(std::lower_bound(kLatencyBucketBounds.begin(),
                                           kLatencyBucketBounds.end(), seconds) -
                          kLatencyBucketBounds.begin());

  std::lock_guard<std::mutex> lock(calls_mu_);
  auto method_it = calls_.find(method);
  if (method_it == calls_.end()) {
    method_it = calls_.emplace(std::string(method), CodeMap()).first;
  }
  CodeMap& codes = method_it->second;
  auto code_it = codes.find(code);
  if (code_it == codes.end()) {
    code_it = codes.emplace(std::string(code), CallSeries()).first;
  }
  CallSeries& series = code_it->second;
  ++series.counts[bucket];
  ++series.count;
  series.sum_seconds += seconds;
}

uint64_t Metrics::CallCount(absl::string_view method, absl::string_view code) const {
  std::lock_guard<std::mutex> lock(calls_mu_);
  const auto method_it = calls_.find(method);
  if (method_it == calls_.end()) return 0;
  const auto code_it = method_it->second.find(code);
  return code_it == method_it->second.end() ? 0 : code_it->second.count;
}

void Metrics::AddGauge(std::string name, std::string help, std::function<double()> read,
                       Labels labels) {
  AddSeries(Gauge{std::move(name), std::move(help), std::move(read), std::move(labels),
                  /*counter=*/false});
}

void Metrics::AddCounter(std::string name, std::string help, std::function<double()> read,
                         Labels labels) {
  AddSeries(Gauge{std::move(name), std::move(help), std::move(read), std::move(labels),
                  /*counter=*/true});
}

void Metrics::AddSeries(Gauge series) {
  if (!IsValidMetricName(series.name)) GaugeBug(series.name, "not a valid metric name");
  if (IsCallFamilyName(series.name)) GaugeBug(series.name, "the name of a call metric");
  if (!series.read) GaugeBug(series.name, "empty read function");
  for (const auto& [label, value] : series.labels) {
    if (!IsValidMetricName(label) || label.find(':') != std::string::npos) {
      GaugeBug(series.name, absl::StrCat("not a valid label name: ", label));
    }
  }

  std::lock_guard<std::mutex> lock(gauges_mu_);
  for (const auto& other : gauges_) {
    if (other->name != series.name) continue;
    if (other->counter != series.counter) {
      GaugeBug(series.name, "a gauge and a counter of that name");
    }
    series.help = other->help;  // The family's, from its first series added.
  }
  auto gauge = std::make_shared<const Gauge>(std::move(series));
  const auto key = [](const Gauge& g) { return std::tie(g.name, g.labels); };
  const auto it = std::lower_bound(
      gauges_.begin(), gauges_.end(), gauge,
      [&](const std::shared_ptr<const Gauge>& a, const std::shared_ptr<const Gauge>& b) {
        return key(*a) < key(*b);
      });
  if (it != gauges_.end() && key(**it) == key(*gauge)) {
    GaugeBug(gauge->name, "a series of that name and labels exists");
  }
  gauges_.insert(it, std::move(gauge));
}

std::string Metrics::RenderPrometheus() const {
  CallMap calls;
  {
    std::lock_guard<std::mutex> lock(calls_mu_);
    calls = calls_;
  }
  std::vector<std::shared_ptr<const Gauge>> gauges;
  {
    std::lock_guard<std::mutex> lock(gauges_mu_);
    gauges = gauges_;
  }

  // The le label of each bucket, formatted once.
  std::array<std::string, kLatencyBucketBounds.size() + 1> le;
  for (size_t i = 0; i < kLatencyBucketBounds.size(); ++i) {
    le[i] = FormatValue(kLatencyBucketBounds[i]);
  }
  le.back() = "+Inf";

  std::string out;
  AppendFamilyHeader(out, kCallsName, kCallsHelp, "counter");
  for (const auto& [method, codes] : calls) {
    for (const auto& [code, series] : codes) {
      absl::StrAppend(&out, kCallsName);
      AppendCallLabels(out, method, code);
      absl::StrAppend(&out, "} ", series.count, "\n");
    }
  }

  AppendFamilyHeader(out, kLatencyName, kLatencyHelp, "histogram");
  for (const auto& [method, codes] : calls) {
    for (const auto& [code, series] : codes) {
      uint64_t cumulative = 0;
      for (size_t i = 0; i < series.counts.size(); ++i) {
        cumulative += series.counts[i];
        absl::StrAppend(&out, kLatencyName, "_bucket");
        AppendCallLabels(out, method, code);
        absl::StrAppend(&out, ",le=\"", le[i], "\"} ", cumulative, "\n");
      }
      absl::StrAppend(&out, kLatencyName, "_sum");
      AppendCallLabels(out, method, code);
      absl::StrAppend(&out, "} ", FormatValue(series.sum_seconds), "\n");
      absl::StrAppend(&out, kLatencyName, "_count");
      AppendCallLabels(out, method, code);
      absl::StrAppend(&out, "} ", series.count, "\n");
    }
  }

  for (size_t i = 0; i < gauges.size(); ++i) {
    const Gauge& gauge = *gauges[i];
    if (i == 0 || gauges[i - 1]->name != gauge.name) {
      // The first series of the family: its help is the family's.
      AppendFamilyHeader(out, gauge.name, gauge.help,
                         gauge.counter ? "counter" : "gauge");
    }
    absl::StrAppend(&out, gauge.name);
    for (size_t l = 0; l < gauge.labels.size(); ++l) {
      absl::StrAppend(&out, l == 0 ? "{" : ",", gauge.labels[l].first, "=\"");
      AppendLabelValue(out, gauge.labels[l].second);
      out += '"';
    }
    if (!gauge.labels.empty()) out += '}';
    absl::StrAppend(&out, " ", FormatValue(gauge.read()), "\n");
  }
  return out;
}

}  // namespace parapath
