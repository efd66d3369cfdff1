#include "cg/json_util.h"

#include "cg/error.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cg::json {

namespace {

std::string readWholeFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, 0, std::string("cannot open: ") + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Levenshtein distance, for "did you mean" on a misspelt key.
size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

// The start of `value` as compact JSON (what dump() writes), stopping once `out` holds
// more than `limit` characters. dump() itself would write all of it, recursing once per
// level: a value nested a million deep (a 2 MB file of '[') overflowed the stack when
// an error message quoted it (found by tests/fuzz/fuzz_scene). Here each level adds a
// character before it recurses, so the depth stays below `limit`.
void preview(const nlohmann::json& value, std::string& out, size_t limit) {
    if (out.size() > limit) return;
    if (value.is_array() || value.is_object()) {
        const bool object = value.is_object();
        out += object ? '{' : '[';
        bool first = true;
        for (auto it = value.begin(); it != value.end(); ++it) {
            if (out.size() > limit) return;
            if (!first) out += ',';
            first = false;
            if (object) out += nlohmann::json(it.key()).dump() + ':';
            preview(*it, out, limit);
        }
        out += object ? '}' : ']';
    } else if (value.is_string() && value.get_ref<const std::string&>().size() > limit) {
        // Cut, and any UTF-8 sequence cut with it replaced rather than thrown about.
        out += nlohmann::json(value.get_ref<const std::string&>().substr(0, limit + 1))
                   .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    } else {
        out += value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    }
}

std::string formatNumber(double x) {
    std::ostringstream out;
    out << x;
    return out.str();
}

// "line:column" of the first number outside strings that overflows a double, or "1:1".
std::string numberOutOfRange(const std::string& text) {
    size_t line = 1, column = 1;
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            size_t end = i + 1;
            while (end < text.size() && std::strchr("0123456789.eE+-", text[end])) ++end;
            const double x = std::strtod(text.substr(i, end - i).c_str(), nullptr);
            if (std::isinf(x)) return std::to_string(line) + ":" + std::to_string(column);
            column += end - i;
            i = end - 1;
            continue;
        }
        if (c == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "1:1";
}

}  // namespace

nlohmann::json parseText(const std::string& text, const std::string& name) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        // e.byte is 1-based and points just past the offending character.
        size_t line = 1, column = 1;
        const size_t end = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
        for (size_t i = 0; i < end; ++i) {
            if (text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        std::string what = e.what();
        // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 3,
        // column 5: syntax error while parsing object - ..."; keep the part after the position.
        const size_t colon = what.find(": ", what.find("column"));
        if (colon != std::string::npos) what = what.substr(colon + 2);
        throw Error(name + ":" + std::to_string(line) + ":" + std::to_string(column) +
                    ": invalid JSON: " + what);
    } catch (const nlohmann::json::exception& e) {
        // A number too large for a double ("1e999") is the one other error the parser
        // raises, and it names no position: find the number.
        throw Error(name + ":" + numberOutOfRange(text) + ": invalid JSON: a number too large for a double (" +
                    std::string(e.what()).substr(std::string(e.what()).find(']') + 2) + ")");
    }
}

nlohmann::json parseFile(const std::string& path) { return parseText(readWholeFile(path), path); }

Node::Node(const nlohmann::json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

void Node::error(const std::string& what) const {
    throw Error(file_ + ": " + (path_.empty() ? std::string("top level") : path_) + ": " + what);
}

std::string Node::describe() const {
    std::string text;
    preview(*value_, text, 40);
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
}

bool Node::has(const std::string& key) const {
    return value_->is_object() && value_->contains(key);
}

Node Node::get(const std::string& key) const {
    if (!value_->is_object()) error("expected an object, got " + describe());
    auto it = value_->find(key);
    const std::string childPath = path_.empty() ? key : path_ + "." + key;
    if (it == value_->end()) Node(*value_, file_, childPath).error("missing (required)");
    return Node(*it, file_, childPath);
}

void Node::allowKeys(std::initializer_list<const char*> allowed) const {
    if (!value_->is_object()) error("expected an object, got " + describe());
    for (auto it = value_->begin(); it != value_->end(); ++it) {
        bool known = false;
        const char* nearest = nullptr;
        size_t nearestDistance = 3;  // suggest only close matches
        for (const char* name : allowed) {
            if (it.key() == name) {
                known = true;
                break;
            }
            const size_t d = editDistance(it.key(), name);
            if (d < nearestDistance) {
                nearestDistance = d;
                nearest = name;
            }
        }
        if (known) continue;
        std::string list;
        for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
        const std::string childPath = path_.empty() ? it.key() : path_ + "." + it.key();
        Node(*it, file_, childPath)
            .error(nearest ? "unknown key; did you mean \"" + std::string(nearest) + "\"?"
                           : "unknown key; expected one of: " + list);
    }
}

size_t Node::size() const {
    if (!value_->is_array()) error("expected an array, got " + describe());
    return value_->size();
}

Node Node::operator[](size_t index) const {
    if (!value_->is_array()) error("expected an array, got " + describe());
    if (index >= value_->size()) error("has no element " + std::to_string(index));
    return Node((*value_)[index], file_, path_ + "[" + std::to_string(index) + "]");
}

std::string Node::string() const {
    if (!value_->is_string()) error("expected a string, got " + describe());
    return value_->get<std::string>();
}

bool Node::boolean() const {
    if (!value_->is_boolean()) error("expected true or false, got " + describe());
    return value_->get<bool>();
}

double Node::number() const {
    if (!value_->is_number()) error("expected a number, got " + describe());
    const double x = value_->get<double>();
    if (!std::isfinite(x)) error("expected a finite number, got " + describe());
    return x;
}

double Node::number(double lo, double hi) const {
    const double x = number();
    if (!(x >= lo && x <= hi)) {
        error("expected a number in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " +
              describe());
    }
    return x;
}

double Node::positive() const {
    const double x = number();
    if (!(x > 0.0)) error("expected a number > 0, got " + describe());
    return x;
}

int Node::integer(int lo, int hi) const {
    if (!value_->is_number_integer()) error("expected a whole number, got " + describe());
    const long long x = value_->get<long long>();
    if (x < lo || x > hi) {
        error("expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
              "], got " + describe());
    }
    return static_cast<int>(x);
}

glm::vec3 Node::vec3() const {
    if (!value_->is_array() || value_->size() != 3) {
        error("expected an array of 3 numbers, got " + describe());
    }
    // Positions and directions become floats and are squared (lengths, normalising): past
    // 1e18 a square overflows float, and a direction of finite numbers would become NaN.
    constexpr double kLargest = 1e18;
    return glm::vec3(static_cast<float>((*this)[0].number(-kLargest, kLargest)),
                     static_cast<float>((*this)[1].number(-kLargest, kLargest)),
                     static_cast<float>((*this)[2].number(-kLargest, kLargest)));
}

glm::vec3 Node::colour(double lo, double hi) const {
    if (value_->is_number()) return glm::vec3(static_cast<float>(number(lo, hi)));
    if (!value_->is_array() || value_->size() != 3) {
        error("expected a colour: an array of 3 numbers or one number, got " + describe());
    }
    return glm::vec3(static_cast<float>((*this)[0].number(lo, hi)),
                     static_cast<float>((*this)[1].number(lo, hi)),
                     static_cast<float>((*this)[2].number(lo, hi)));
}

glm::vec2 Node::vec2() const {
    if (!value_->is_array() || value_->size() != 2) {
        error("expected an array of 2 numbers, got " + describe());
    }
    return glm::vec2(static_cast<float>((*this)[0].number()), static_cast<float>((*this)[1].number()));
}

double Node::number(const std::string& key, double fallback, double lo, double hi) const {
    return has(key) ? get(key).number(lo, hi) : fallback;
}

int Node::integer(const std::string& key, int fallback, int lo, int hi) const {
    return has(key) ? get(key).integer(lo, hi) : fallback;
}

std::string Node::string(const std::string& key, const std::string& fallback) const {
    return has(key) ? get(key).string() : fallback;
}

glm::vec3 Node::colour(const std::string& key, glm::vec3 fallback, double lo, double hi) const {
    return has(key) ? get(key).colour(lo, hi) : fallback;
}

glm::vec3 Node::vec3(const std::string& key, glm::vec3 fallback) const {
    return has(key) ? get(key).vec3() : fallback;
}

bool Node::boolean(const std::string& key, bool fallback) const {
    return has(key) ? get(key).boolean() : fallback;
}

}  // namespace cg::json
