// Test certificates made with the openssl program at run time, into a fresh
// temporary folder that is removed afterwards: nothing secret is committed.
//
//   ca.pem                 a CA (EC P-256, valid one day)
//   server.pem/.key        signed by it, for DNS:localhost and IP:127.0.0.1
//   client.pem/.key        signed by it, for client authentication
//   other_ca.pem           an unrelated CA
//   other_client.pem/.key  signed by the unrelated CA
//
// Not thread-safe while Make runs; the files may be read from any thread
// afterwards.

#ifndef PARAPATH_TESTS_INTEGRATION_TEST_CERTIFICATES_H_
#define PARAPATH_TESTS_INTEGRATION_TEST_CERTIFICATES_H_

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "core/status_macros.h"

namespace parapath::integration {

class TestCertificates {
 public:
  // Makes every file, or says which openssl command failed (its output is in
  // the message). UNAVAILABLE when there is no openssl program.
  [[nodiscard]] static absl::StatusOr<TestCertificates> Make() {
    if (std::system("openssl version >/dev/null 2>&1") != 0) {
      return absl::UnavailableError("no openssl program on PATH");
    }
    std::string pattern =
        (std::filesystem::temp_directory_path() / "parapath-certs-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      return absl::InternalError("mkdtemp failed");
    }
    TestCertificates certs(pattern);
    RETURN_IF_ERROR(certs.MakeAll());
    return certs;
  }

  TestCertificates(TestCertificates&& other) noexcept : dir_(std::move(other.dir_)) {
    other.dir_.clear();
  }
  TestCertificates& operator=(TestCertificates&&) = delete;
  ~TestCertificates() {
    if (dir_.empty()) return;
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  // The path of `name` in the folder, e.g. Path("server.key").
  [[nodiscard]] std::string Path(const std::string& name) const {
    return (std::filesystem::path(dir_) / name).string();
  }
  // The contents of Path(name); empty when unreadable.
  [[nodiscard]] std::string Read(const std::string& name) const {
    std::ifstream in(Path(name), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)),
                       std::istreambuf_iterator<char>());
  }
  // Writes `text` to Path(name) and returns the path.
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
    return Path(name);
  }
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  explicit TestCertificates(std::string dir) : dir_(std::move(dir)) {}

  absl::Status Run(const std::string& args) const {
    const std::string log = Path("openssl.log");
    const std::string command =
        absl::StrCat("cd '", dir_, "' && openssl ", args, " >'", log, "' 2>&1");
    if (std::system(command.c_str()) != 0) {
      return absl::InternalError(
          absl::StrCat("openssl ", args, " failed:\n", Read("openssl.log")));
    }
    return absl::OkStatus();
  }

  // A self-signed CA NAME.pem with its key NAME.key.
  absl::Status MakeCa(const std::string& name) const {
    return Run(absl::StrCat(
        "req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 1 "
        "-keyout ",
        name, ".key -out ", name, ".pem -subj /CN=parapath-test-", name,
        " -addext basicConstraints=critical,CA:TRUE"
        " -addext keyUsage=critical,keyCertSign,cRLSign"));
  }

  // NAME.pem and NAME.key signed by CA, with the extensions `extensions`.
  absl::Status MakeLeaf(const std::string& name, const std::string& ca,
                        const std::string& extensions) const {
    Write(name + ".ext", extensions);
    RETURN_IF_ERROR(Run(absl::StrCat(
        "req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout ", name,
        ".key -out ", name, ".csr -subj /CN=parapath-test-", name)));
    return Run(absl::StrCat("x509 -req -days 1 -in ", name, ".csr -CA ", ca,
                            ".pem -CAkey ", ca, ".key -CAcreateserial -out ", name,
                            ".pem -extfile ", name, ".ext"));
  }

  absl::Status MakeAll() const {
    RETURN_IF_ERROR(MakeCa("ca"));
    RETURN_IF_ERROR(MakeCa("other_ca"));
    RETURN_IF_ERROR(MakeLeaf("server", "ca",
                             "subjectAltName=DNS:localhost,IP:127.0.0.1\n"
                             "extendedKeyUsage=serverAuth\n"));
    RETURN_IF_ERROR(MakeLeaf("client", "ca", "extendedKeyUsage=clientAuth\n"));
    return MakeLeaf("other_client", "other_ca", "extendedKeyUsage=clientAuth\n");
  }

  std::string dir_;
};

}  // namespace parapath::integration

#endif  // PARAPATH_TESTS_INTEGRATION_TEST_CERTIFICATES_H_
