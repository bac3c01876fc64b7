#pragma once
/// \file errors.h
/// Typed exceptions and the always-on input check of the testbed.
///
/// Library code never prints or exits: it throws one of these, and the `vfsd` tool maps them to exit
/// codes (InvalidInput and IoError on input -> 2, everything else -> 1).

#include <sstream>
#include <stdexcept>
#include <string>

namespace vfsd {

/// Bad user input: a malformed file, a wrong key, a value out of range, an impossible configuration.
class InvalidInput : public std::invalid_argument {
 public:
  explicit InvalidInput(const std::string& what) : std::invalid_argument(what) {}
};

/// A file could not be read or written (missing, unreadable, disk full).
class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& what) : std::runtime_error(what) {}
};

/// A numerical method failed: a factorisation, an integrator below its minimum step, a NaN.
class SolverFailure : public std::runtime_error {
 public:
  explicit SolverFailure(const std::string& what) : std::runtime_error(what) {}
};

/// A requested backend (GL context, device) is not available on this machine.
class BackendUnavailable : public std::runtime_error {
 public:
  explicit BackendUnavailable(const std::string& what) : std::runtime_error(what) {}
};

namespace detail {
template <class... Args>
std::string concat(const Args&... args) {
  std::ostringstream os;
  os.precision(10);
  (os << ... << args);
  return os.str();
}
}  // namespace detail

}  // namespace vfsd

/// Always-on precondition for user-facing input: throws vfsd::InvalidInput with the message built
/// from the remaining arguments (streamed), e.g. VFSD_CHECK(n >= 3, "inner: ", n, " points, need 3").
#define VFSD_CHECK(cond, ...)                                       \
  do {                                                              \
    if (!(cond)) throw ::vfsd::InvalidInput(::vfsd::detail::concat(__VA_ARGS__)); \
  } while (false)

/// Throws an exception of type `type` with a streamed message.
#define VFSD_THROW(type, ...) throw type(::vfsd::detail::concat(__VA_ARGS__))

/// Internal invariant, on unless VFSD_DISABLE_ASSERTS is defined (independent of NDEBUG).
#ifndef VFSD_DISABLE_ASSERTS
#define VFSD_ASSERT(cond)                                                                     \
  do {                                                                                        \
    if (!(cond))                                                                              \
      throw std::logic_error(::vfsd::detail::concat("internal error: ", #cond, " at ", __FILE__, \
                                                    ":", __LINE__));                          \
  } while (false)
#else
#define VFSD_ASSERT(cond) ((void)0)
#endif
