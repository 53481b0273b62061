#include "proto/json.h"

#include <fstream>
#include <string>

#include "absl/strings/match.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/queries.pb.h"

namespace parapath {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ParseJson, AcceptsProtoAndJsonFieldNames) {
  v1::PlanRequest a;
  ASSERT_TRUE(
      ParseJson(R"({"options": {"theta_slices": 90, "include_cps": true}})", "a", &a)
          .ok());
  v1::PlanRequest b;
  ASSERT_TRUE(
      ParseJson(R"({"options": {"thetaSlices": 90, "includeCps": true}})", "b", &b).ok());
  EXPECT_EQ(a.options().theta_slices(), 90u);
  EXPECT_TRUE(a.options().include_cps());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a, b));
}

TEST(ParseJson, ReadsEnumNamesAndNonFiniteNumbers) {
  v1::PlanRequest r;
  ASSERT_TRUE(ParseJson(R"({"start": {"x": "NaN", "y": "-Infinity"},
                             "options": {"objective": "CPS_CENTER"}})",
                        "r", &r)
                  .ok());
  EXPECT_EQ(r.options().objective(), v1::CPS_CENTER);
  EXPECT_TRUE(std::isnan(r.start().x()));
  EXPECT_TRUE(std::isinf(r.start().y()));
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
    v1::PlanRequest r;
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
  v1::PlanResponse r;
  r.set_status(v1::FOUND);
  r.mutable_stats()->set_theta_slices(360);
  const absl::StatusOr<std::string> json = ToJson(r, JsonStyle::kCompact);
  ASSERT_TRUE(json.ok());
  EXPECT_TRUE(absl::StrContains(*json, R"("theta_slices":360)")) << *json;
  EXPECT_TRUE(absl::StrContains(*json, R"("candidates_checked":0)")) << *json;
  EXPECT_TRUE(absl::StrContains(*json, R"("status":"FOUND")")) << *json;
  EXPECT_FALSE(absl::StrContains(*json, "\n"));
  EXPECT_FALSE(absl::StrContains(*json, R"("path")"))
      << *json;  // Unset messages stay out.

  const absl::StatusOr<std::string> pretty = ToJson(r, JsonStyle::kPretty);
  ASSERT_TRUE(pretty.ok());
  EXPECT_TRUE(absl::StrContains(*pretty, "\n"));
  EXPECT_NE(pretty->back(), '\n');
}

TEST(ToJson, RoundTripsDoublesExactly) {
  v1::PlanResponse r;
  r.set_status(v1::FOUND);
  r.mutable_path()->set_theta(0.1 + 0.2);
  r.mutable_path()->set_length(1.0 / 3.0);
  r.mutable_path()->mutable_control()->set_x(-1e-300);
  for (JsonStyle style : {JsonStyle::kCompact, JsonStyle::kPretty}) {
    const absl::StatusOr<std::string> json = ToJson(r, style);
    ASSERT_TRUE(json.ok());
    v1::PlanResponse back;
    ASSERT_TRUE(ParseJson(*json, "json", &back).ok());
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(r, back)) << *json;
  }
}

TEST(ToJson, LeavesTheUnsetSceneSourceOut) {
  v1::PlanRequest r;
  r.set_scene_id("abc");
  const absl::StatusOr<std::string> json = ToJson(r, JsonStyle::kCompact);
  ASSERT_TRUE(json.ok());
  EXPECT_TRUE(absl::StrContains(*json, R"("scene_id":"abc")")) << *json;
  EXPECT_FALSE(absl::StrContains(*json, R"("scene":)")) << *json;
  v1::PlanRequest back;
  ASSERT_TRUE(ParseJson(*json, "json", &back).ok()) << *json;
  EXPECT_EQ(back.scene_source_case(), v1::PlanRequest::kSceneId);
}

}  // namespace
}  // namespace parapath
