#pragma once
// Two kinds of checks: CODT_VERIFY for problems of the user's input (always on; throws codt::Error,
// which main turns into one line on stderr and a non-zero exit), and assert() for internal invariants.
#include <sstream>
#include <stdexcept>
#include <string>

namespace codt {

/// An error the user can act on: the message says what is wrong, where, and what to do.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace codt

#define CODT_VERIFY(cond, msg)                 \
  do {                                         \
    if (!(cond)) {                             \
      std::ostringstream codt_verify_stream_;  \
      codt_verify_stream_ << msg;              \
      throw ::codt::Error(codt_verify_stream_.str()); \
    }                                          \
  } while (false)
