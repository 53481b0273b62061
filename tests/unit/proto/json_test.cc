#include "proto/json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/plan3.pb.h"
#include "parapath/v1/queries.pb.h"

namespace parapath {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ParseJson, AcceptsProtoAndJsonFieldNames) {
  v1::PlanPathRequest a;
  ASSERT_TRUE(
      ParseJson(R"({"options": {"theta_slices": 90, "include_cps": true}})", "a", &a)
          .ok());
  v1::PlanPathRequest b;
  ASSERT_TRUE(
      ParseJson(R"({"options": {"thetaSlices": 90, "includeCps": true}})", "b", &b).ok());
  EXPECT_EQ(a.options().theta_slices(), 90u);
  EXPECT_TRUE(a.options().include_cps());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a, b));
}

TEST(ParseJson, ReadsEnumNamesAndNonFiniteNumbers) {
  v1::PlanPathRequest r;
  ASSERT_TRUE(ParseJson(R"({"start": {"x": "NaN", "y": "-Infinity"},
                             "options": {"objective": "CPS_CENTER"}})",
                        "r", &r)
                  .ok());
  EXPECT_EQ(r.options().objective(), v1::OBJECTIVE_CPS_CENTER);
  EXPECT_TRUE(std::isnan(r.start().x()));
  EXPECT_TRUE(std::isinf(r.start().y()));
}

// Files of v1's first draft (the shared scenes and queries, examples written
// before the rename) name enum values without their type's prefix.
TEST(ParseJson, ReadsTheDraftsEnumNamesAsTheCurrentOnes) {
  const std::string old_style = R"({
    "scene": {"workspace": {"points": [{"x": 0, "y": 0}, {"x": 10, "y": 0},
                                       {"x": 10, "y": 10}]}},
    "start": {"x": 1, "y": 1}, "goal": {"x": 8, "y": 2},
    "options": {"theta_slices": 90, "objective": "SAFEST", "robotRadius": 0.5}})";
  const std::string new_style = R"({
    "scene": {"workspace": {"points": [{"x": 0, "y": 0}, {"x": 10, "y": 0},
                                       {"x": 10, "y": 10}]}},
    "start": {"x": 1, "y": 1}, "goal": {"x": 8, "y": 2},
    "options": {"theta_slices": 90, "objective": "OBJECTIVE_SAFEST",
                "robot_radius": 0.5}})";
  v1::PlanPathRequest from_old;
  ASSERT_TRUE(ParseJson(old_style, "old.json", &from_old).ok());
  v1::PlanPathRequest from_new;
  ASSERT_TRUE(ParseJson(new_style, "new.json", &from_new).ok());
  EXPECT_EQ(from_old.options().objective(), v1::OBJECTIVE_SAFEST);
  EXPECT_EQ(from_old.options().robot_radius(), 0.5);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(from_old, from_new))
      << from_old.DebugString() << "\nvs\n"
      << from_new.DebugString();

  // Every old name, in a response too (status) and in a repeated message.
  for (const auto& [old_name, value] : std::vector<std::pair<std::string, v1::Objective>>{
           {"SHORTEST", v1::OBJECTIVE_SHORTEST},
           {"SAFEST", v1::OBJECTIVE_SAFEST},
           {"CPS_CENTER", v1::OBJECTIVE_CPS_CENTER},
           {"WIDEST_RANGE", v1::OBJECTIVE_WIDEST_RANGE},
           {"FIRST_FOUND", v1::OBJECTIVE_FIRST_FOUND}}) {
    SCOPED_TRACE(old_name);
    v1::PlanOptions options;
    ASSERT_TRUE(
        ParseJson(absl::StrCat(R"({"objective": ")", old_name, R"("})"), "o", &options)
            .ok());
    EXPECT_EQ(options.objective(), value);
  }
  for (const auto& [old_name, value] :
       std::vector<std::pair<std::string, v1::PlanStatus>>{
           {"FOUND", v1::PLAN_STATUS_FOUND},
           {"NO_PARABOLIC_PATH", v1::PLAN_STATUS_NO_PARABOLIC_PATH},
           {"FOUND_CHAIN", v1::PLAN_STATUS_FOUND_CHAIN}}) {
    SCOPED_TRACE(old_name);
    v1::PlanBatchResponse response;
    ASSERT_TRUE(ParseJson(absl::StrCat(R"({"status": ")", old_name,
                                       R"(", "index": 3, "path": {"length": 2.5}})"),
                          "r", &response)
                    .ok());
    EXPECT_EQ(response.status(), value);
    EXPECT_EQ(response.index(), 3u);
    EXPECT_EQ(response.path().length(), 2.5);
  }
  // A name that is neither is still refused, naming the source.
  v1::PlanOptions options;
  const absl::Status s =
      ParseJson(R"({"objective": "OBJECTIVE_FASTEST"})", "f.json", &options);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(s.message(), "f.json: ")) << s;
}

// The shared scenes are files of the draft ("objective": "SAFEST"); the
// examples are the same requests written with the current names.
TEST(ReadJsonFile, ReadsASharedDraftFileAsItsCurrentExample) {
  const std::string shared = std::string(PARAPATH_SHARED_SCENES) + "/basic";
  if (!std::filesystem::is_directory(shared)) {
    GTEST_SKIP() << shared << " is absent (the shared data sits beside the checkout)";
  }
  for (const std::string name : {"walls", "hexagon_workspace"}) {
    SCOPED_TRACE(name);
    v1::PlanPathRequest old_file;
    const absl::Status read_old =
        ReadJsonFile(absl::StrCat(shared, "/", name, ".request.json"), &old_file);
    ASSERT_TRUE(read_old.ok()) << read_old;
    v1::PlanPathRequest new_file;
    const absl::Status read_new = ReadJsonFile(
        absl::StrCat(PARAPATH_SOURCE_DIR, "/examples/", name, ".request.json"),
        &new_file);
    ASSERT_TRUE(read_new.ok()) << read_new;
    EXPECT_NE(old_file.options().objective(), v1::OBJECTIVE_UNSPECIFIED);
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(old_file, new_file));
  }
}

// The draft's PlanOptions3 had PlanOptions' fields flat; they now live in
// PlanOptions3.plan.
TEST(ParseJson, ReadsTheDraftsFlat3dOptionsIntoPlan) {
  const std::string old_style = R"({
    "start": {"x": 1, "y": 5, "z": 5}, "goal": {"x": 9, "y": 5, "z": 5},
    "options": {"theta_slices": 90, "phiSlices": 8, "objective": "SAFEST",
                "robot_radius": 0.25, "includeCps": true, "path_samples": 4,
                "reference_normal": {"x": 0, "y": 1, "z": 0}}})";
  const std::string new_style = R"({
    "start": {"x": 1, "y": 5, "z": 5}, "goal": {"x": 9, "y": 5, "z": 5},
    "options": {"plan": {"theta_slices": 90, "objective": "OBJECTIVE_SAFEST",
                         "robot_radius": 0.25, "include_cps": true, "path_samples": 4},
                "phi_slices": 8, "reference_normal": {"x": 0, "y": 1, "z": 0}}})";
  v1::PlanPath3Request from_old;
  ASSERT_TRUE(ParseJson(old_style, "old3.json", &from_old).ok());
  v1::PlanPath3Request from_new;
  ASSERT_TRUE(ParseJson(new_style, "new3.json", &from_new).ok());
  EXPECT_EQ(from_old.options().plan().theta_slices(), 90u);
  EXPECT_EQ(from_old.options().plan().objective(), v1::OBJECTIVE_SAFEST);
  EXPECT_EQ(from_old.options().phi_slices(), 8u);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(from_old, from_new))
      << from_old.DebugString() << "\nvs\n"
      << from_new.DebugString();

  // A key that is a field of neither PlanOptions3 nor PlanOptions is refused.
  v1::PlanOptions3 options;
  EXPECT_EQ(ParseJson(R"({"theta_slice": 90})", "typo.json", &options).code(),
            absl::StatusCode::kInvalidArgument);
}

// Written JSON uses the current names, and reads back to the same message.
TEST(ToJson, WritesTheCurrentEnumNamesThatReadBack) {
  v1::PlanBatchResponse r;
  r.set_status(v1::PLAN_STATUS_NO_PARABOLIC_PATH);
  r.set_index(7);
  r.mutable_error()->set_code(3);
  r.mutable_error()->set_message("queries[7].start: inside scene.obstacles[0]");
  const absl::StatusOr<std::string> json = ToJson(r, JsonStyle::kCompact);
  ASSERT_TRUE(json.ok());
  EXPECT_TRUE(absl::StrContains(*json, R"("status":"PLAN_STATUS_NO_PARABOLIC_PATH")"))
      << *json;
  EXPECT_TRUE(absl::StrContains(*json, R"("code":3)")) << *json;
  v1::PlanBatchResponse back;
  ASSERT_TRUE(ParseJson(*json, "line", &back).ok());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(r, back));
}

TEST(FindEnumValue, TakesTheNameWithOrWithoutThePrefix) {
  const google::protobuf::EnumDescriptor& objective = *v1::Objective_descriptor();
  ASSERT_NE(FindEnumValue(objective, "WIDEST_RANGE"), nullptr);
  EXPECT_EQ(FindEnumValue(objective, "WIDEST_RANGE")->number(),
            v1::OBJECTIVE_WIDEST_RANGE);
  EXPECT_EQ(FindEnumValue(objective, "OBJECTIVE_WIDEST_RANGE")->number(),
            v1::OBJECTIVE_WIDEST_RANGE);
  EXPECT_EQ(FindEnumValue(*v1::PlanStatus_descriptor(), "FOUND_CHAIN")->number(),
            v1::PLAN_STATUS_FOUND_CHAIN);
  EXPECT_EQ(FindEnumValue(objective, "FASTEST"), nullptr);
  EXPECT_EQ(FindEnumValue(objective, "PLAN_STATUS_FOUND"), nullptr);
}

TEST(ParseJson, NamesTheSourceOfEveryError) {
  struct Case {
    std::string name;
    std::string json;
  };
  const Case cases[] = {
      {"unknown field", R"({"strat": {"x": 1}})"},
      {"misspelt nested field", R"({"options": {"theta_slice": 9}})"},
      {"bad enum name", R"({"options": {"objective": "FASTEST"}})"},
      {"wrong type", R"({"start": {"x": "one"}})"},
      {"syntax", R"({"start" {"x": 1}})"},
      {"unterminated", R"({"start": {"x": 1)"},
      {"not an object", "[]"},
      {"empty", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    v1::PlanPathRequest r;
    const absl::Status s = ParseJson(c.json, "dir/request.json", &r);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_TRUE(absl::StartsWith(s.message(), "dir/request.json: ")) << s.message();
  }
}

TEST(ReadJsonFile, ReadsAFile) {
  const std::string path =
      WriteTemp("queries.json", R"({"queries": [{"start": {"x": 1, "y": 2}}]})");
  v1::QuerySet q;
  ASSERT_TRUE(ReadJsonFile(path, &q).ok());
  ASSERT_EQ(q.queries_size(), 1);
  EXPECT_EQ(q.queries(0).start().y(), 2.0);
}

TEST(ReadJsonFile, ReportsAMissingFile) {
  v1::QuerySet q;
  const std::string path = testing::TempDir() + "no_such_file.json";
  const absl::Status s = ReadJsonFile(path, &q);
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(absl::StartsWith(s.message(), path)) << s.message();
}

TEST(ReadJsonFile, ReportsADirectory) {
  v1::QuerySet q;
  const std::string path = testing::TempDir();
  const absl::Status s = ReadJsonFile(path, &q);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(s.message(), path)) << s.message();
}

TEST(ReadJsonFile, ReportsAnEmptyFile) {
  const std::string path = WriteTemp("empty.json", " \n");
  v1::QuerySet q;
  const absl::Status s = ReadJsonFile(path, &q);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(s.message(), path + ": empty")) << s.message();
}

TEST(ReadJsonFile, ReportsATypoWithTheFileName) {
  const std::string path = WriteTemp("typo.json", R"({"querys": []})");
  v1::QuerySet q;
  const absl::Status s = ReadJsonFile(path, &q);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(s.message(), path + ": ")) << s.message();
  EXPECT_TRUE(absl::StrContains(s.message(), "querys")) << s.message();
}

TEST(ReadJsonFile, RefusesAFileOverTheLimit) {
  const std::string path = WriteTemp("big.json", R"({"queries": []})");
  v1::QuerySet q;
  const absl::Status s = ReadJsonFile(path, &q, 4);
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(absl::StartsWith(s.message(), path + ": ")) << s.message();
}

TEST(ToJson, WritesProtoNamesAndDefaults) {
  v1::PlanPathResponse r;
  r.set_status(v1::PLAN_STATUS_FOUND);
  r.mutable_stats()->set_theta_slices(360);
  const absl::StatusOr<std::string> json = ToJson(r, JsonStyle::kCompact);
  ASSERT_TRUE(json.ok());
  EXPECT_TRUE(absl::StrContains(*json, R"("theta_slices":360)")) << *json;
  EXPECT_TRUE(absl::StrContains(*json, R"("candidates_checked":0)")) << *json;
  EXPECT_TRUE(absl::StrContains(*json, R"("status":"PLAN_STATUS_FOUND")")) << *json;
  EXPECT_FALSE(absl::StrContains(*json, "\n"));
  EXPECT_FALSE(absl::StrContains(*json, R"("path")"))
      << *json;  // Unset messages stay out.

  const absl::StatusOr<std::string> pretty = ToJson(r, JsonStyle::kPretty);
  ASSERT_TRUE(pretty.ok());
  EXPECT_TRUE(absl::StrContains(*pretty, "\n"));
  EXPECT_NE(pretty->back(), '\n');
}

TEST(ToJson, RoundTripsDoublesExactly) {
  v1::PlanPathResponse r;
  r.set_status(v1::PLAN_STATUS_FOUND);
  r.mutable_path()->set_theta(0.1 + 0.2);
  r.mutable_path()->set_length(1.0 / 3.0);
  r.mutable_path()->mutable_control()->set_x(-1e-300);
  for (JsonStyle style : {JsonStyle::kCompact, JsonStyle::kPretty}) {
    const absl::StatusOr<std::string> json = ToJson(r, style);
    ASSERT_TRUE(json.ok());
    v1::PlanPathResponse back;
    ASSERT_TRUE(ParseJson(*json, "json", &back).ok());
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(r, back)) << *json;
  }
}

TEST(ToJson, LeavesTheUnsetSceneSourceOut) {
  v1::PlanPathRequest r;
  r.set_scene_id("abc");
  const absl::StatusOr<std::string> json = ToJson(r, JsonStyle::kCompact);
  ASSERT_TRUE(json.ok());
  EXPECT_TRUE(absl::StrContains(*json, R"("scene_id":"abc")")) << *json;
  EXPECT_FALSE(absl::StrContains(*json, R"("scene":)")) << *json;
  v1::PlanPathRequest back;
  ASSERT_TRUE(ParseJson(*json, "json", &back).ok()) << *json;
  EXPECT_EQ(back.scene_source_case(), v1::PlanPathRequest::kSceneId);
}

}  // namespace
}  // namespace parapath
