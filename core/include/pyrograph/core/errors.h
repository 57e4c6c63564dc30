// Typed exceptions thrown by core on misuse (as OpenVDB does: errors by kind).
#pragma once

#include <stdexcept>
#include <string>

namespace pyro {

// Base of every exception core throws.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A SimulationDesc field is out of its allowed range, not finite, or inconsistent.
// field() names the offending field as a dotted path, e.g. "emitters[0].rate".
class InvalidDescriptionError : public Error {
public:
    InvalidDescriptionError(std::string field, const std::string& problem)
        : Error(field + ": " + problem), field_(std::move(field)) {}
    const std::string& field() const { return field_; }

private:
    std::string field_;
};

// An operation was cancelled by its progress callback.
class CancelledError : public Error {
public:
    using Error::Error;
};

}  // namespace pyro
