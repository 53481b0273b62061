// CheckServerTarget: the --server targets gRPC accepts pass, and each kind of
// mistake is INVALID_ARGUMENT saying what is wrong.

#include "client/server_target.h"

#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

TEST(CheckServerTarget, AcceptsWhatGrpcAccepts) {
  for (const std::string target :
       {"127.0.0.1:50051", "localhost:50051", "parapath-0.parapath.svc:443",
        "[::1]:50051", "[2001:db8::1]:1", "dns:///localhost:50051",
        "dns:///parapath-headless:50051", "dns://8.8.8.8/parapath:50051",
        "dns:localhost:50051", "ipv4:127.0.0.1:50051",
        "ipv4:10.0.0.1:50051,10.0.0.2:50052", "ipv6:[::1]:50051",
        "ipv6:[::1]:50051,[fe80::1]:50052", "unix:/tmp/parapath.sock",
        "unix:relative.sock", "unix:///tmp/parapath.sock", "unix-abstract:parapath",
        "localhost:65535"}) {
    SCOPED_TRACE(target);
    EXPECT_TRUE(CheckServerTarget(target).ok()) << CheckServerTarget(target);
  }
}

TEST(CheckServerTarget, SaysWhatIsWrong) {
  struct Case {
    std::string target;
    std::string why;  // The start of the message.
  };
  for (const Case& c : std::vector<Case>{
           {"", "empty"},
           {"127.0.0.1", "no port"},
           {"localhost", "no port"},
           {"localhost:", "the port is empty"},
           {"localhost:0", "the port \"0\" is not a number from 1 to 65535"},
           {"localhost:65536", "the port \"65536\" is not a number from 1 to 65535"},
           {"localhost:http", "the port \"http\" is not a number"},
           {":50051", "no host"},
           {"::1", "an IPv6 address needs brackets and a port"},
           {"fe80::1:50051", "an IPv6 address needs brackets"},
           {"[::1]", "no port"},
           {"[::1]:", "the port is empty"},
           {"[not-ipv6]:50051", "\"[not-ipv6]\" is not a bracketed IPv6 address"},
           {"http://127.0.0.1:50051", "gRPC targets take no http:// scheme"},
           {"https://parapath.example.com:443", "gRPC targets take no https:// scheme"},
           {"grpc://localhost:50051", "unknown scheme grpc://"},
           {"dns:///localhost", "no port"},
           {"dns:///localhost:", "the port is empty"},
           {"dns://8.8.8.8", "dns: wants dns:///HOST:PORT"},
           {"dns:///", "no address"},
           {"ipv4:localhost:50051", "\"localhost\" is not an IPv4 address"},
           {"ipv4:127.0.0.1", "no port"},
           {"ipv4:127.0.0.1:50051,", "no address"},
           {"ipv6:::1", "an IPv6 address needs brackets and a port"},
           {"ipv6:[::1]", "no port"},
           {"ipv6:127.0.0.1:50051", "ipv6: takes bracketed IPv6 addresses"},
           {"unix:", "unix: names no socket"},
           {"unix://host/tmp/x.sock", "unix: wants unix:PATH"},
           {"unix-abstract:", "unix-abstract: names no socket"},
           {"local host:50051", "\"local host\" is not a host name or address"},
       }) {
    SCOPED_TRACE(c.target);
    const absl::Status s = CheckServerTarget(c.target);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_TRUE(absl::StartsWith(s.message(), c.why)) << s.message();
  }
}

}  // namespace
}  // namespace parapath
