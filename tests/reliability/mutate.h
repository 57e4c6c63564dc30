// Deterministic mutations of a JSON text, for the "never throws" tests: byte-level damage
// (flips, cuts, insertions, truncation) and structural damage (a value replaced by one of
// another type or an extreme number, a key removed, an element duplicated).
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace pyro::reliability {

class Mutator {
public:
    explicit Mutator(std::uint64_t seed) : rng_(seed) {}
    // One mutation of `text`; `structural` picks the JSON-aware kind when the text parses.
    std::string mutate(const std::string& text);

private:
    std::string bytes(const std::string& text);
    std::string structure(const std::string& text);
    std::size_t below(std::size_t n) { return n == 0 ? 0 : std::size_t(rng_() % n); }
    std::mt19937_64 rng_;
};

}  // namespace pyro::reliability
