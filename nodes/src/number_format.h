// Number formatting shared by messages, presets and the runtime export.
#pragma once

#include <charconv>
#include <string>

#include "pyrograph/nodes/declaration.h"

namespace pyro::nodes {

// Shortest text that reads back as the same double, without an exponent for ordinary
// magnitudes ("0.1", "100000", "2e-11").
inline std::string formatNumber(double v) {
    char buf[400];
    const double a = v < 0 ? -v : v;
    const bool plain = a == 0.0 || (a >= 1e-4 && a < 1e15);
    auto r = plain ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                   : std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// A parameter's declared range as messages write it: "[0.0001, 10] m".
inline std::string declaredRangeText(const ParamDecl& p) {
    std::string r = "[" + formatNumber(p.min) + ", " + formatNumber(p.max) + "]";
    if (!p.unit.empty()) r += " " + p.unit;
    return r;
}

// The double whose shortest text is the shortest text of `f`, so that JSON shows 0.1 rather
// than 0.10000000149011612, and reading that double back and rounding it to float gives `f`
// exactly. Falls back to the exact value of `f` in the rare case rounding twice would differ.
inline double floatForJson(float f) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    double d = static_cast<double>(f);
    std::from_chars(buf, r.ptr, d);  // not strtod: that reads "0.1" as 0 under a comma-decimal locale
    return static_cast<float>(d) == f ? d : static_cast<double>(f);
}

}  // namespace pyro::nodes
