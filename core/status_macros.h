// Status plumbing macros: one line per fallible call, for functions that
// return absl::Status or absl::StatusOr<U>.
//
//   RETURN_IF_ERROR(expr);
//     expr is an absl::Status. Evaluates it once; if it is not ok, returns it
//     from the enclosing function.
//
//   ASSIGN_OR_RETURN(lhs, expr);
//     expr is an absl::StatusOr<T>. Evaluates it once; if it is not ok,
//     returns its status from the enclosing function; otherwise moves the
//     value into lhs, which is either a declaration (`Scene scene`,
//     `const auto& x`, `std::unique_ptr<T> p`) or an existing lvalue
//     (`*out`, `query.options`). T may be move-only.
//
// Both return the status unchanged: a caller that must add to the message or
// change the code writes the check out by hand.
//
// Limits: ASSIGN_OR_RETURN expands to several statements, so it cannot be the
// unbraced body of an if, else or loop, and at most one may appear per source
// line (its temporary is named after __LINE__). A lhs whose type holds a
// comma outside parentheses (std::pair<A, B> x) needs a type alias.
//
// Macros hold no state; they may be used from any thread.

#ifndef PARAPATH_CORE_STATUS_MACROS_H_
#define PARAPATH_CORE_STATUS_MACROS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define RETURN_IF_ERROR(expr)                                  \
  do {                                                         \
    if (::absl::Status parapath_status_macros_status = (expr); \
        !parapath_status_macros_status.ok()) {                 \
      return parapath_status_macros_status;                    \
    }                                                          \
  } while (false)

#define ASSIGN_OR_RETURN(lhs, expr)             \
  PARAPATH_STATUS_MACROS_ASSIGN_OR_RETURN_IMPL( \
      PARAPATH_STATUS_MACROS_CONCAT(parapath_status_macros_or_, __LINE__), lhs, expr)

// Implementation details; not for direct use.
#define PARAPATH_STATUS_MACROS_CONCAT_INNER(a, b) a##b
#define PARAPATH_STATUS_MACROS_CONCAT(a, b) PARAPATH_STATUS_MACROS_CONCAT_INNER(a, b)
// lhs cannot be parenthesised (it may be a declaration), nor can statusor (a
// name).
// NOLINTBEGIN(bugprone-macro-parentheses)
#define PARAPATH_STATUS_MACROS_ASSIGN_OR_RETURN_IMPL(statusor, lhs, expr) \
  auto statusor = (expr);                                                 \
  if (!statusor.ok()) {                                                   \
    return std::move(statusor).status();                                  \
  }                                                                       \
  lhs = *std::move(statusor)
// NOLINTEND(bugprone-macro-parentheses)

#endif  // PARAPATH_CORE_STATUS_MACROS_H_
