#include "mutate.h"

#include <limits>
#include <vector>

#include <nlohmann/json.hpp>

namespace pyro::reliability {

std::string Mutator::mutate(const std::string& text) {
    return below(3) == 0 ? bytes(text) : structure(text);
}

std::string Mutator::bytes(const std::string& text) {
    std::string s = text;
    if (s.empty()) return std::string(1, char(below(256)));
    switch (below(5)) {
        case 0:  // flip a byte
            s[below(s.size())] = char(below(256));
            break;
        case 1: {  // cut a range
            const std::size_t a = below(s.size());
            s.erase(a, below(64) + 1);
            break;
        }
        case 2: {  // insert structural characters
            static const char* bits[] = {"[", "]", "{", "}", ",", ":", "\"", "-", "1e999", "null", "\\u0000"};
            s.insert(below(s.size() + 1), bits[below(std::size(bits))]);
            break;
        }
        case 3:  // truncate
            s.resize(below(s.size()));
            break;
        default: {  // duplicate a slice
            const std::size_t a = below(s.size());
            const std::size_t n = below(std::min<std::size_t>(s.size() - a, 200)) + 1;
            s.insert(below(s.size() + 1), s.substr(a, n));
            break;
        }
    }
    return s;
}

std::string Mutator::structure(const std::string& text) {
    nlohmann::ordered_json doc = nlohmann::ordered_json::parse(text, nullptr, false);
    if (doc.is_discarded()) return bytes(text);
    // Collect every value's pointer, then damage one.
    std::vector<nlohmann::ordered_json*> values;
    std::vector<nlohmann::ordered_json*> parents;
    std::vector<std::string> keys;
    const auto walk = [&](auto&& self, nlohmann::ordered_json& v, nlohmann::ordered_json* parent,
                          const std::string& key) -> void {
        values.push_back(&v);
        parents.push_back(parent);
        keys.push_back(key);
        if (v.is_object())
            for (auto it = v.begin(); it != v.end(); ++it) self(self, it.value(), &v, it.key());
        else if (v.is_array())
            for (std::size_t i = 0; i < v.size(); ++i) self(self, v[i], &v, std::to_string(i));
    };
    walk(walk, doc, nullptr, "");
    const std::size_t pick = below(values.size());
    nlohmann::ordered_json& target = *values[pick];
    nlohmann::ordered_json* parent = parents[pick];
    const std::string key = keys[pick];
    switch (below(12)) {
        case 0: target = nullptr; break;
        case 1: target = -1; break;
        case 2: target = 1e308; break;
        case 3: target = -1e308; break;
        case 4: target = std::numeric_limits<std::int64_t>::max(); break;
        case 5: target = "not a value"; break;
        case 6: target = nlohmann::ordered_json::array(); break;
        case 7: target = nlohmann::ordered_json::object(); break;
        case 8: target = 0; break;
        case 9:  // remove the key / element
            if (parent && parent->is_object()) parent->erase(key);
            else if (parent && parent->is_array()) parent->erase(std::stoul(key));
            break;
        case 10:  // duplicate an array element
            if (parent && parent->is_array()) {
                const nlohmann::ordered_json copy = target;  // push_back may reallocate
                parent->push_back(copy);
            }
            else target = std::numeric_limits<std::uint64_t>::max();
            break;
        default:  // a tiny number (denormal range)
            target = 1e-310;
            break;
    }
    return doc.dump(below(2) ? -1 : 2);
}

}  // namespace pyro::reliability
