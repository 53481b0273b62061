// The check of a `--server` target before any channel is made, so that a
// mistake in the address is reported as what it is, instead of as "cannot
// reach server" or a DNS failure after gRPC's retries. One check for the
// CLI's 2D and 3D commands alike.
//
// Accepted, as gRPC reads them (https://grpc.github.io/grpc/core/md_doc_naming.html):
//   HOST:PORT                       a name, an IPv4 address or [IPv6]:PORT
//   dns:[//AUTHORITY/]HOST:PORT     e.g. dns:///parapath-headless:50051
//   ipv4:ADDRESS:PORT[,...]         IPv4 addresses only
//   ipv6:[ADDRESS]:PORT[,...]       IPv6 addresses, bracketed
//   unix:PATH, unix:///ABSOLUTE     a Unix domain socket
//   unix-abstract:NAME              a Linux abstract socket
// A port is required wherever there is a host (gRPC would take a bare host
// to mean port 443) and must be 1 to 65535.
//
// Pure function; thread-safe.

#ifndef PARAPATH_CLIENT_SERVER_TARGET_H_
#define PARAPATH_CLIENT_SERVER_TARGET_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace parapath {

// OK for a target of the forms above; otherwise INVALID_ARGUMENT saying what
// is wrong, e.g. "no port; want HOST:PORT, e.g. 127.0.0.1:50051" (the caller
// names the flag and the target before it).
[[nodiscard]] absl::Status CheckServerTarget(absl::string_view target);

}  // namespace parapath

#endif  // PARAPATH_CLIENT_SERVER_TARGET_H_
