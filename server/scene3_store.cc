#include "server/scene3_store.h"

#include <openssl/evp.h>

#include <utility>

#include "absl/strings/str_cat.h"
#include "google/protobuf/io/coded_stream.h"
#include "google/protobuf/io/zero_copy_stream_impl_lite.h"

namespace parapath {

std::string Scene3Id(const v1::Scene3& scene) {
  std::string bytes = "Scene3:";
  {
    google::protobuf::io::StringOutputStream out(&bytes);
    google::protobuf::io::CodedOutputStream coded(&out);
    coded.SetSerializationDeterministic(true);
    scene.SerializeToCodedStream(&coded);
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id = "sha256:";
  for (unsigned int i = 0; i < length; ++i) {
    id.push_back(kHex[digest[i] >> 4]);
    id.push_back(kHex[digest[i] & 15]);
  }
  return id;
}

absl::Status Scene3Store::Put(const std::string& id,
                              std::shared_ptr<const Scene3> scene) {
  const size_t size = scene->ByteSize() + id.size();
  if (size > max_bytes_) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "scene: needs ", size, " bytes, more than the scene store's limit of ",
        max_bytes_, " (--scene-store-bytes)"));
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (auto it = index_.find(id); it != index_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second);
    return absl::OkStatus();
  }
  lru_.push_front({id, std::move(scene), size});
  index_[id] = lru_.begin();
  bytes_ += size;
  while (bytes_ > max_bytes_) {
    bytes_ -= lru_.back().bytes;
    index_.erase(lru_.back().id);
    lru_.pop_back();
  }
  return absl::OkStatus();
}

std::shared_ptr<const Scene3> Scene3Store::Get(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = index_.find(id);
  if (it == index_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->scene;
}

}  // namespace parapath
