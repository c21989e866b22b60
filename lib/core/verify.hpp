#pragma once
// Two kinds of checks, both always on: CODT_VERIFY for problems of the user's input (throws codt::Error,
// which main turns into one line on stderr and exit 2), and CODT_INVARIANT for the library's own
// invariants (throws codt::InternalError: "internal error: ...", exit 3).
#include <sstream>
#include <stdexcept>
#include <string>

namespace codt {

/// An error the user can act on: the message says what is wrong, where, and what to do.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken internal invariant: a bug of codt, not of the input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace codt

// Throws `type` with the streamed message when cond is false.
#define CODT_CHECK_OR_THROW(cond, type, msg)     \
  do {                                           \
    if (!(cond)) {                               \
      std::ostringstream codt_check_stream_;     \
      codt_check_stream_ << msg;                 \
      throw type(codt_check_stream_.str());      \
    }                                            \
  } while (false)

#define CODT_VERIFY(cond, msg) CODT_CHECK_OR_THROW(cond, ::codt::Error, msg)
#define CODT_INVARIANT(cond, msg) CODT_CHECK_OR_THROW(cond, ::codt::InternalError, msg)
