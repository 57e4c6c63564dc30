#include "pyrograph/nodes/json_io.h"

#include <fstream>
#include <set>
#include <system_error>
#include <vector>

namespace pyro::nodes {

std::string pointerToken(const std::string& token) {
    std::string r;
    for (char c : token) {
        if (c == '~') r += "~0";
        else if (c == '/') r += "~1";
        else r += c;
    }
    return "/" + r;
}

namespace {

// A SAX handler that builds nothing: it tracks where it is (for the JSON pointer of an error),
// refuses nesting deeper than kMaxJsonDepth and refuses duplicate keys.
class Checker {
public:
    using json = nlohmann::ordered_json;
    std::optional<JsonProblem> problem;

    bool null() { return value(); }
    bool boolean(bool) { return value(); }
    bool number_integer(json::number_integer_t) { return value(); }
    bool number_unsigned(json::number_unsigned_t) { return value(); }
    bool number_float(json::number_float_t, const json::string_t&) { return value(); }
    bool string(json::string_t&) { return value(); }
    bool binary(json::binary_t&) { return value(); }
    bool start_object(std::size_t) { return open(false); }
    bool start_array(std::size_t) { return open(true); }
    bool end_object() { frames_.pop_back(); return true; }
    bool end_array() { frames_.pop_back(); return true; }
    bool key(json::string_t& k) {
        Frame& f = frames_.back();
        f.token = k;
        if (!f.keys.insert(k).second) {
            problem = JsonProblem{pointer(), "duplicate key '" + k + "'"};
            return false;
        }
        return true;
    }
    bool parse_error(std::size_t position, const std::string& lastToken, const nlohmann::detail::exception& ex) {
        std::string what = ex.what();
        // nlohmann's text is "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
        if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        // Inside an array the element being read when the error struck has not been counted
        // yet (a value is counted once it parsed), so the pointer names the next index.
        if (!frames_.empty() && frames_.back().array) {
            Frame& f = frames_.back();
            f.token = std::to_string(f.index + 1);
        }
        problem = JsonProblem{pointer(), "not valid JSON: " + what};
        (void)position;
        (void)lastToken;
        return false;
    }

private:
    struct Frame {
        bool array = false;
        long long index = -1;
        std::string token;
        std::set<std::string> keys;
    };
    std::vector<Frame> frames_;

    void enterValue() {
        if (!frames_.empty() && frames_.back().array) {
            Frame& f = frames_.back();
            f.token = std::to_string(++f.index);
        }
    }
    bool value() { enterValue(); return true; }
    bool open(bool array) {
        enterValue();
        if (int(frames_.size()) >= kMaxJsonDepth) {
            problem = JsonProblem{pointer(), "nested more than " + std::to_string(kMaxJsonDepth) +
                                                 " levels deep: refused"};
            return false;
        }
        frames_.push_back(Frame{array, -1, {}, {}});
        return true;
    }
    std::string pointer() const {
        std::string p;
        for (const Frame& f : frames_)
            if (!f.token.empty()) p += pointerToken(f.token);
        return p;
    }
};

}  // namespace

namespace {

std::string scalarText(const nlohmann::ordered_json& j) {
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool flat(const nlohmann::ordered_json& a) {
    for (const auto& x : a)
        if (x.is_structured()) return false;
    return true;
}

void pretty(const nlohmann::ordered_json& j, int depth, std::string& out) {
    const std::string pad(std::size_t(depth + 1) * 2, ' ');
    const std::string closePad(std::size_t(depth) * 2, ' ');
    if (j.is_object()) {
        if (j.empty()) { out += "{}"; return; }
        out += "{\n";
        bool first = true;
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (!first) out += ",\n";
            first = false;
            out += pad + scalarText(nlohmann::ordered_json(it.key())) + ": ";
            pretty(it.value(), depth + 1, out);
        }
        out += "\n" + closePad + "}";
    } else if (j.is_array()) {
        if (j.empty()) { out += "[]"; return; }
        if (flat(j)) {
            out += "[";
            for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + scalarText(j[i]);
            out += "]";
            return;
        }
        out += "[\n";
        for (std::size_t i = 0; i < j.size(); ++i) {
            if (i) out += ",\n";
            out += pad;
            pretty(j[i], depth + 1, out);
        }
        out += "\n" + closePad + "]";
    } else {
        out += scalarText(j);
    }
}

}  // namespace

std::string prettyJson(const nlohmann::ordered_json& j) {
    std::string out;
    pretty(j, 0, out);
    out += "\n";
    return out;
}

std::optional<JsonProblem> parseJsonSafely(const std::string& text, nlohmann::ordered_json& out) {
    try {
        if (text.find_first_not_of(" \t\r\n") == std::string::npos)
            return JsonProblem{"", "empty document: expected a JSON object"};
        Checker checker;
        const bool ok = nlohmann::ordered_json::sax_parse(text, &checker);
        if (!ok || checker.problem)
            return checker.problem ? *checker.problem : JsonProblem{"", "not valid JSON"};
        out = nlohmann::ordered_json::parse(text);
        return std::nullopt;
    } catch (const nlohmann::json::exception& e) {
        return JsonProblem{"", std::string("not valid JSON: ") + e.what()};
    } catch (const std::bad_alloc&) {
        return JsonProblem{"", "out of memory while parsing"};
    }
}

std::optional<std::string> readTextFile(const std::filesystem::path& path, std::string& out) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) return "cannot read the file: " + ec.message();
    if (ec || !fs::exists(st)) return std::string("no such file");
    if (fs::is_directory(st)) return std::string("is a directory, not a file");
    if (!fs::is_regular_file(st)) return std::string("not a regular file");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) return "cannot read the file size: " + ec.message();
    if (size > kMaxJsonFileBytes)
        return "file too large (" + std::to_string(size) + " bytes; the limit is " +
               std::to_string(kMaxJsonFileBytes / (1024 * 1024)) + " MiB)";
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::string("cannot open the file for reading");
    out.assign(static_cast<std::size_t>(size), '\0');
    in.read(out.data(), std::streamsize(size));
    if (in.gcount() != std::streamsize(size)) return std::string("could not read the whole file");
    return std::nullopt;
}

}  // namespace pyro::nodes
