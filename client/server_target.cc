#include "client/server_target.h"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

constexpr char kWant[] = "want HOST:PORT, e.g. 127.0.0.1:50051";

absl::Status Invalid(absl::string_view why) { return absl::InvalidArgumentError(why); }

bool IsPort(absl::string_view port) {
  uint32_t number = 0;
  return !port.empty() && port.size() <= 5 &&
         std::all_of(
             port.begin(), port.end(),
             [](char c) { return absl::ascii_isdigit(static_cast<unsigned char>(c)); }) &&
         absl::SimpleAtoi(port, &number) && number >= 1 && number <= 65535;
}

bool IsIpv4(absl::string_view address) {
  in_addr parsed{};
  return inet_pton(AF_INET, std::string(address).c_str(), &parsed) == 1;
}

bool IsIpv6(absl::string_view address) {
  in6_addr parsed{};
  return inet_pton(AF_INET6, std::string(address).c_str(), &parsed) == 1;
}

bool IsHostName(absl::string_view host) {
  return std::all_of(host.begin(), host.end(), [](char c) {
    return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ||
           c == '_';
  });
}

// What HOST may be: kAny is a name, an IPv4 address or a bracketed IPv6
// address.
enum class Host { kAny, kIpv4, kIpv6 };

// HOST:PORT, HOST of `kind`.
absl::Status CheckHostPort(absl::string_view hostport, Host kind) {
  if (hostport.empty()) return Invalid(absl::StrCat("no address; ", kWant));
  if (hostport.front() != '[' && IsIpv6(hostport)) {
    return Invalid("an IPv6 address needs brackets and a port, e.g. [::1]:50051");
  }
  const size_t colon = hostport.rfind(':');
  const size_t bracket = hostport.rfind(']');
  if (colon == absl::string_view::npos ||
      (bracket != absl::string_view::npos && colon < bracket)) {
    return Invalid(absl::StrCat("no port; ", kWant));
  }
  const absl::string_view host = hostport.substr(0, colon);
  const absl::string_view port = hostport.substr(colon + 1);
  if (port.empty()) return Invalid(absl::StrCat("the port is empty; ", kWant));
  if (!IsPort(port)) {
    return Invalid(
        absl::StrCat("the port \"", port, "\" is not a number from 1 to 65535"));
  }
  if (host.empty()) return Invalid(absl::StrCat("no host; ", kWant));
  if (host.front() == '[') {
    const absl::string_view inside = host.substr(1, host.size() - 2);
    if (host.back() != ']' || !IsIpv6(inside)) {
      return Invalid(absl::StrCat("\"", host, "\" is not a bracketed IPv6 address"));
    }
    if (kind == Host::kIpv4) return Invalid("ipv4: takes IPv4 addresses only");
    return absl::OkStatus();
  }
  if (host.find(':') != absl::string_view::npos) {
    return Invalid("an IPv6 address needs brackets, e.g. [::1]:50051");
  }
  if (kind == Host::kIpv6) {
    return Invalid("ipv6: takes bracketed IPv6 addresses, e.g. ipv6:[::1]:50051");
  }
  if (kind == Host::kIpv4 && !IsIpv4(host)) {
    return Invalid(absl::StrCat("\"", host, "\" is not an IPv4 address"));
  }
  if (!IsHostName(host)) {
    return Invalid(absl::StrCat("\"", host, "\" is not a host name or address; ", kWant));
  }
  return absl::OkStatus();
}

// A comma-separated list of HOST:PORT (the ipv4: and ipv6: schemes).
absl::Status CheckAddressList(absl::string_view list, Host kind) {
  for (absl::string_view address : absl::StrSplit(list, ',')) {
    RETURN_IF_ERROR(CheckHostPort(address, kind));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status CheckServerTarget(absl::string_view target) {
  if (target.empty()) return Invalid(absl::StrCat("empty; ", kWant));
  const size_t colon = target.find(':');
  const absl::string_view scheme =
      colon == absl::string_view::npos ? "" : target.substr(0, colon);
  const absl::string_view rest =
      colon == absl::string_view::npos ? "" : target.substr(colon + 1);
  const std::string lower = absl::AsciiStrToLower(scheme);
  if (lower == "dns") {
    absl::string_view path = rest;
    if (absl::ConsumePrefix(&path, "//")) {
      const size_t slash = path.find('/');
      if (slash == absl::string_view::npos) {
        return Invalid("dns: wants dns:///HOST:PORT or dns://AUTHORITY/HOST:PORT");
      }
      path = path.substr(slash + 1);
    }
    return CheckHostPort(path, Host::kAny);
  }
  if (lower == "ipv4") return CheckAddressList(rest, Host::kIpv4);
  if (lower == "ipv6") return CheckAddressList(rest, Host::kIpv6);
  if (lower == "unix" || lower == "unix-abstract") {
    absl::string_view path = rest;
    if (lower == "unix" && absl::ConsumePrefix(&path, "//") &&
        !absl::StartsWith(path, "/")) {
      return Invalid("unix: wants unix:PATH or unix:///ABSOLUTE/PATH (no authority)");
    }
    if (path.empty()) return Invalid(absl::StrCat(scheme, ": names no socket"));
    return absl::OkStatus();
  }
  if (absl::StartsWith(rest, "//")) {
    if (lower == "http" || lower == "https") {
      return Invalid(absl::StrCat("gRPC targets take no ", scheme, ":// scheme; ", kWant,
                                  lower == "https" ? " (with --tls-ca for TLS)" : ""));
    }
    return Invalid(absl::StrCat("unknown scheme ", scheme,
                                "://; want HOST:PORT, dns:///HOST:PORT, ipv4:, ipv6: "
                                "or unix:"));
  }
  return CheckHostPort(target, Host::kAny);
}

}  // namespace parapath
