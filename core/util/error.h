#pragma once
/// \file Errors a user can act on.
///
/// Every failure that reaches a user says *what* went wrong and *where*: a file, a
/// line/column or JSON path inside it, or a graph node id. Messages are formatted
/// "WHERE: WHAT" so the CLI can print "envylight: error: WHERE: WHAT".
#include <stdexcept>
#include <string>

namespace envy {

/// An error with a location and a human-readable cause.
class Error : public std::runtime_error {
public:
    /// \p where is a file path, "file:line:col", a node id…; may be empty.
    Error(const std::string& where, const std::string& what);
    explicit Error(const std::string& what) : Error(std::string(), what) {}

    const std::string& where() const { return where_; }
    const std::string& what_only() const { return what_; }

private:
    std::string where_;
    std::string what_;
};

/// Thrown by long computations when their progress callback asks them to stop.
class Cancelled : public Error {
public:
    Cancelled() : Error("cancelled") {}
};

}  // namespace envy
