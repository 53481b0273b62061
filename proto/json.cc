#include "proto/json.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"

namespace parapath {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::EnumDescriptor;
using google::protobuf::EnumValueDescriptor;
using google::protobuf::FieldDescriptor;

std::string MessageOf(const google::protobuf::util::Status& status) {
  return std::string(status.message().data(), status.message().size());
}

google::protobuf::util::Status Parse(absl::string_view json,
                                     google::protobuf::Message* message) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  return google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), message, options);
}

// "PlanStatus" -> "PLAN_STATUS_": the prefix of the type's value names.
std::string EnumPrefix(const EnumDescriptor& type) {
  std::string prefix;
  for (const char c : type.name()) {
    if (absl::ascii_isupper(static_cast<unsigned char>(c)) && !prefix.empty()) {
      prefix += '_';
    }
    prefix += absl::ascii_toupper(static_cast<unsigned char>(c));
  }
  return prefix + "_";
}

// The field a JSON key names: its proto name or its JSON (lowerCamel) name.
const FieldDescriptor* FieldOf(const Descriptor& type, const std::string& key) {
  if (const FieldDescriptor* field = type.FindFieldByName(key); field != nullptr) {
    return field;
  }
  for (int i = 0; i < type.field_count(); ++i) {
    if (type.field(i)->json_name() == key) return type.field(i);
  }
  return nullptr;
}

bool Upgrade(const Descriptor& type, google::protobuf::Struct* object);

// Upgrades one value of `field` (an element, for a repeated field).
bool UpgradeValue(const FieldDescriptor& field, google::protobuf::Value* value) {
  if (field.type() == FieldDescriptor::TYPE_ENUM && value->has_string_value() &&
      field.enum_type()->FindValueByName(value->string_value()) == nullptr) {
    const EnumValueDescriptor* named =
        FindEnumValue(*field.enum_type(), value->string_value());
    if (named == nullptr) return false;
    value->set_string_value(named->name());
    return true;
  }
  if (field.type() == FieldDescriptor::TYPE_MESSAGE && value->has_struct_value()) {
    return Upgrade(*field.message_type(), value->mutable_struct_value());
  }
  return false;
}

// Rewrites a draft-v1 JSON object of `type` into the current form (see
// json.h); true when anything changed.
bool Upgrade(const Descriptor& type, google::protobuf::Struct* object) {
  bool changed = false;
  auto& fields = *object->mutable_fields();
  // A message that embeds its 2D twin's options as `plan` (PlanOptions3): the
  // draft's flat keys of that twin move into it.
  const FieldDescriptor* plan = type.FindFieldByName("plan");
  if (plan != nullptr && plan->type() == FieldDescriptor::TYPE_MESSAGE &&
      !plan->is_repeated()) {
    std::vector<std::string> moved;
    for (const auto& [key, value] : fields) {
      if (FieldOf(type, key) == nullptr &&
          FieldOf(*plan->message_type(), key) != nullptr) {
        moved.push_back(key);
      }
    }
    if (!moved.empty()) {
      google::protobuf::Value& inner = fields[plan->name()];
      if (!inner.has_struct_value()) inner.mutable_struct_value();
      for (const std::string& key : moved) {
        auto& inner_fields = *inner.mutable_struct_value()->mutable_fields();
        if (inner_fields.count(key) == 0) {
          inner_fields[key] = fields[key];
          fields.erase(key);
        }
      }
      changed = true;
    }
  }
  for (auto& [key, value] : fields) {
    const FieldDescriptor* field = FieldOf(type, key);
    if (field == nullptr || field->is_map()) continue;
    if (field->is_repeated() && value.has_list_value()) {
      for (google::protobuf::Value& element :
           *value.mutable_list_value()->mutable_values()) {
        changed |= UpgradeValue(*field, &element);
      }
    } else {
      changed |= UpgradeValue(*field, &value);
    }
  }
  return changed;
}

}  // namespace

const EnumValueDescriptor* FindEnumValue(const EnumDescriptor& type,
                                         absl::string_view name) {
  const std::string own(name);
  if (const EnumValueDescriptor* value = type.FindValueByName(own); value != nullptr) {
    return value;
  }
  return type.FindValueByName(EnumPrefix(type) + own);
}

absl::Status ParseJson(absl::string_view json, absl::string_view source,
                       google::protobuf::Message* message) {
  message->Clear();
  google::protobuf::util::Status status = Parse(json, message);
  if (!status.ok()) {
    // Perhaps a file of v1's first draft: read it as a JSON tree, rewrite the
    // draft's forms and parse again. Current files never take this path.
    google::protobuf::Value tree;
    if (Parse(json, &tree).ok() && tree.has_struct_value() &&
        Upgrade(*message->GetDescriptor(), tree.mutable_struct_value())) {
      std::string upgraded;
      if (google::protobuf::util::MessageToJsonString(tree, &upgraded).ok()) {
        message->Clear();
        status = Parse(upgraded, message);
      }
    }
  }
  if (!status.ok()) {
    message->Clear();
    return absl::InvalidArgumentError(absl::StrCat(source, ": not a valid ",
                                                   message->GetTypeName(),
                                                   " in JSON: ", MessageOf(status)));
  }
  return absl::OkStatus();
}

absl::Status ReadJsonFile(const std::string& path, google::protobuf::Message* message,
                          size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": is a directory, not a file"));
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    const std::string reason = error != 0 ? std::strerror(error) : "cannot open";
    if (error == ENOENT) return absl::NotFoundError(absl::StrCat(path, ": ", reason));
    return absl::UnavailableError(absl::StrCat(path, ": ", reason));
  }
  // Read in chunks rather than by the file's size, so that pipes work too.
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      return absl::ResourceExhaustedError(
          absl::StrCat(path, ": over the limit of ", max_bytes, " bytes"));
    }
  }
  if (in.bad()) return absl::UnavailableError(absl::StrCat(path, ": read failed"));
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": empty, expected a ", message->GetTypeName(), " in JSON"));
  }
  return ParseJson(text, path, message);
}

absl::StatusOr<std::string> ToJson(const google::protobuf::Message& message,
                                   JsonStyle style) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = style == JsonStyle::kPretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  const google::protobuf::util::Status status =
      google::protobuf::util::MessageToJsonString(message, &out, options);
  if (!status.ok()) {
    return absl::InternalError(absl::StrCat("cannot print ", message.GetTypeName(),
                                            " as JSON: ", MessageOf(status)));
  }
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

}  // namespace parapath
