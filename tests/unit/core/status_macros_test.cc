// Tests of core/status_macros.h: RETURN_IF_ERROR and ASSIGN_OR_RETURN return
// the error unchanged, go on when ok, evaluate their expression exactly once,
// and ASSIGN_OR_RETURN moves (move-only) values into declarations and lvalues.

#include "core/status_macros.h"

#include <memory>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

// Counts its calls and returns `status`.
absl::Status CountedStatus(absl::Status status, int* calls) {
  ++*calls;
  return status;
}

// Counts its calls and returns `value` or, when `status` is not ok, `status`.
template <typename T>
absl::StatusOr<T> CountedOr(absl::Status status, T value, int* calls) {
  ++*calls;
  if (!status.ok()) return status;
  return value;
}

// Runs RETURN_IF_ERROR on `status`; `*reached` says whether the line after it
// ran.
absl::Status ReturnIfError(absl::Status status, int* calls, bool* reached) {
  RETURN_IF_ERROR(CountedStatus(std::move(status), calls));
  *reached = true;
  return absl::OkStatus();
}

TEST(StatusMacros, ReturnIfErrorGoesOnWhenOk) {
  int calls = 0;
  bool reached = false;
  EXPECT_TRUE(ReturnIfError(absl::OkStatus(), &calls, &reached).ok());
  EXPECT_TRUE(reached);
  EXPECT_EQ(calls, 1);
}

TEST(StatusMacros, ReturnIfErrorReturnsTheErrorUnchangedOnce) {
  int calls = 0;
  bool reached = false;
  const absl::Status error = absl::InvalidArgumentError("scene.obstacles[3]");
  EXPECT_EQ(ReturnIfError(error, &calls, &reached), error);
  EXPECT_FALSE(reached);
  EXPECT_EQ(calls, 1);
}

// RETURN_IF_ERROR is one statement: it may be the unbraced body of an if
// with an else.
absl::Status ReturnIfErrorInIfElse(bool check, absl::Status status, int* calls) {
  if (check)
    RETURN_IF_ERROR(CountedStatus(std::move(status), calls));
  else
    return absl::UnknownError("else branch");
  return absl::OkStatus();
}

TEST(StatusMacros, ReturnIfErrorIsOneStatement) {
  int calls = 0;
  EXPECT_TRUE(ReturnIfErrorInIfElse(true, absl::OkStatus(), &calls).ok());
  EXPECT_EQ(ReturnIfErrorInIfElse(true, absl::NotFoundError("x"), &calls),
            absl::NotFoundError("x"));
  EXPECT_EQ(ReturnIfErrorInIfElse(false, absl::OkStatus(), &calls),
            absl::UnknownError("else branch"));
  EXPECT_EQ(calls, 2);
}

// From a function returning StatusOr<U>, the error becomes that StatusOr.
absl::StatusOr<int> ReturnIfErrorFromStatusOr(absl::Status status) {
  int calls = 0;
  RETURN_IF_ERROR(CountedStatus(std::move(status), &calls));
  return 7;
}

TEST(StatusMacros, ReturnIfErrorWorksInStatusOrFunctions) {
  EXPECT_EQ(ReturnIfErrorFromStatusOr(absl::OkStatus()).value(), 7);
  EXPECT_EQ(ReturnIfErrorFromStatusOr(absl::OutOfRangeError("r")).status(),
            absl::OutOfRangeError("r"));
}

// Declares a std::string with ASSIGN_OR_RETURN and returns it with a suffix.
absl::StatusOr<std::string> AssignDeclaration(absl::Status status, int* calls) {
  ASSIGN_OR_RETURN(std::string text,
                   CountedOr<std::string>(std::move(status), "value", calls));
  return text + "!";
}

TEST(StatusMacros, AssignOrReturnDeclaresTheValue) {
  int calls = 0;
  absl::StatusOr<std::string> ok = AssignDeclaration(absl::OkStatus(), &calls);
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, "value!");
  EXPECT_EQ(calls, 1);
}

TEST(StatusMacros, AssignOrReturnReturnsTheErrorUnchangedOnce) {
  int calls = 0;
  const absl::Status error = absl::ResourceExhaustedError("max_slices");
  EXPECT_EQ(AssignDeclaration(error, &calls).status(), error);
  EXPECT_EQ(calls, 1);
}

// Moves a std::unique_ptr (move-only) into an existing lvalue `*out`, and a
// second one into a declaration; two uses in one function on two lines.
absl::Status AssignMoveOnly(absl::Status first, absl::Status second,
                            std::unique_ptr<int>* out, int* sum, int* calls) {
  ASSIGN_OR_RETURN(*out, CountedOr(std::move(first), std::make_unique<int>(3), calls));
  ASSIGN_OR_RETURN(std::unique_ptr<int> local,
                   CountedOr(std::move(second), std::make_unique<int>(4), calls));
  *sum = **out + *local;
  return absl::OkStatus();
}

TEST(StatusMacros, AssignOrReturnMovesMoveOnlyValues) {
  int calls = 0;
  int sum = 0;
  std::unique_ptr<int> out;
  ASSERT_TRUE(
      AssignMoveOnly(absl::OkStatus(), absl::OkStatus(), &out, &sum, &calls).ok());
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(*out, 3);
  EXPECT_EQ(sum, 7);
  EXPECT_EQ(calls, 2);
}

TEST(StatusMacros, AssignOrReturnStopsAtTheFirstError) {
  int calls = 0;
  int sum = 0;
  std::unique_ptr<int> out;
  EXPECT_EQ(
      AssignMoveOnly(absl::AbortedError("first"), absl::OkStatus(), &out, &sum, &calls),
      absl::AbortedError("first"));
  EXPECT_EQ(out, nullptr);
  EXPECT_EQ(calls, 1);

  calls = 0;
  EXPECT_EQ(
      AssignMoveOnly(absl::OkStatus(), absl::DataLossError("second"), &out, &sum, &calls),
      absl::DataLossError("second"));
  ASSERT_NE(out, nullptr);  // The first assignment happened.
  EXPECT_EQ(*out, 3);
  EXPECT_EQ(sum, 0);  // The line after the failing macro did not run.
  EXPECT_EQ(calls, 2);
}

// The value is moved, not copied, out of the StatusOr: a type that counts its
// copies proves it.
struct CopyCounter {
  explicit CopyCounter(int* copies) : count(copies) {}
  CopyCounter(const CopyCounter& other) : count(other.count) { ++*count; }
  CopyCounter(CopyCounter&& other) noexcept = default;
  CopyCounter& operator=(const CopyCounter& other) {
    if (this != &other) {
      count = other.count;
      ++*count;
    }
    return *this;
  }
  CopyCounter& operator=(CopyCounter&& other) noexcept = default;
  ~CopyCounter() = default;
  int* count;  // Incremented on every copy.
};

absl::StatusOr<CopyCounter> MakeCopyCounter(int* copies) { return CopyCounter(copies); }

absl::Status AssignCopyCounter(int* copies) {
  ASSIGN_OR_RETURN(CopyCounter declared, MakeCopyCounter(copies));
  CopyCounter assigned(copies);
  ASSIGN_OR_RETURN(assigned, MakeCopyCounter(copies));
  return absl::OkStatus();
}

TEST(StatusMacros, AssignOrReturnMovesInsteadOfCopying) {
  int copies = 0;
  ASSERT_TRUE(AssignCopyCounter(&copies).ok());
  EXPECT_EQ(copies, 0);
}

}  // namespace
}  // namespace parapath
