#include "core/scene/json_check.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/util/error.h"

namespace envy {

size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::optional<std::string> closestMatch(std::string_view word, std::span<const std::string_view> candidates) {
    std::optional<std::string> best;
    size_t bestDist = 0;
    // A key with its unit suffix dropped or added ("rotate" for "rotate_deg") is a
    // likely mistake however far apart the edit distance says they are.
    for (std::string_view c : candidates)
        if (word.size() >= 3 && (c.starts_with(word) || word.starts_with(c)) && c.size() >= 3)
            return std::string(c);
    for (std::string_view c : candidates) {
        const size_t d = editDistance(word, c);
        if (!best || d < bestDist) {
            best = std::string(c);
            bestDist = d;
        }
    }
    // A third of the word's length (at least 2) catches typos and transpositions
    // ("materal", "exponnet") without offering unrelated keys.
    if (best && bestDist <= std::max<size_t>(2, word.size() / 3) && bestDist < word.size()) return best;
    return std::nullopt;
}

std::string lineColumnOf(const std::string& file, const std::string& text, size_t byte) {
    byte = std::min(byte, text.size());
    size_t line = 1, lineStart = 0;
    for (size_t i = 0; i < byte; ++i)
        if (text[i] == '\n') {
            ++line;
            lineStart = i + 1;
        }
    return file + ":" + std::to_string(line) + ":" + std::to_string(byte - lineStart + 1);
}

nlohmann::json parseJsonText(const std::string& file, const std::string& text, const std::string& prefix,
                             bool comments) {
    try {
        return nlohmann::json::parse(text, nullptr, true, comments);
    } catch (const nlohmann::json::parse_error& e) {
        // nlohmann says "[json.exception.parse_error.101] parse error at line L, column C:
        // syntax error while parsing …"; keep the cause, put our own file:line:col first
        // (e.byte counts the bytes read, the offending one included).
        std::string msg = e.what();
        if (size_t p = msg.find("parse error"); p != std::string::npos)
            if (size_t colon = msg.find(": ", p); colon != std::string::npos) msg = msg.substr(colon + 2);
        throw Error(lineColumnOf(file, text, e.byte > 0 ? size_t(e.byte) - 1 : 0), prefix + msg);
    } catch (const nlohmann::json::out_of_range& e) {
        // "number overflow parsing '1e400'" (id 406) carries the literal but no position:
        // the literal's first occurrence as a whole token is where it is.
        std::string msg = e.what();
        const size_t q = msg.find('\'');
        const size_t q2 = q == std::string::npos ? q : msg.find('\'', q + 1);
        if (e.id == 406 && q2 != std::string::npos) {
            const std::string literal = msg.substr(q + 1, q2 - q - 1);
            size_t at = 0;
            auto isNumberChar = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'; };
            while ((at = text.find(literal, at)) != std::string::npos) {
                const bool startsToken = at == 0 || !isNumberChar(text[at - 1]);
                const size_t end = at + literal.size();
                if (startsToken && (end == text.size() || !isNumberChar(text[end]))) break;
                ++at;
            }
            throw Error(at == std::string::npos ? file : lineColumnOf(file, text, at),
                        prefix + "the number " + literal + " is beyond the range of a double (±1.8e308)");
        }
        throw Error(file, prefix + msg);
    }
}

std::string formatNumber(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string describeJson(const nlohmann::json& v) {
    switch (v.type()) {
        case nlohmann::json::value_t::null:
            return "null";
        case nlohmann::json::value_t::object:
            return "an object";
        case nlohmann::json::value_t::array:
            return "an array of " + std::to_string(v.size());
        case nlohmann::json::value_t::string: {
            std::string s = v.get<std::string>();
            if (s.size() > 40) s = s.substr(0, 40) + "...";
            return "the string \"" + s + "\"";
        }
        case nlohmann::json::value_t::boolean:
            return v.get<bool>() ? "true" : "false";
        case nlohmann::json::value_t::number_integer:
        case nlohmann::json::value_t::number_unsigned:
        case nlohmann::json::value_t::number_float:
            return "the number " + v.dump();
        default:
            return "a " + std::string(v.type_name());
    }
}

std::string escapePointer(std::string_view key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

namespace {

std::string range(double lo, double hi) {
    if (std::isinf(hi)) return "at least " + formatNumber(lo);
    return "between " + formatNumber(lo) + " and " + formatNumber(hi);
}
}  // namespace

void JsonField::fail(const std::string& what) const {
    if (text_)
        if (const auto at = jsonPointerOffset(*text_, ptr_)) throw Error(lineColumnOf(file_, *text_, *at) + ": " + pointer(), what);
    throw Error(file_ + ": " + pointer(), what);
}

JsonField JsonField::operator[](const char* key) const {
    return JsonField(v_.at(key), file_, ptr_ + "/" + escapePointer(key), text_);
}

JsonField JsonField::at(size_t i) const {
    return JsonField(v_.at(i), file_, ptr_ + "/" + std::to_string(i), text_);
}

void JsonField::requireObject(std::span<const std::string_view> allowed) const {
    if (!v_.is_object()) fail("expected an object, found " + describeJson(v_));
    for (auto it = v_.begin(); it != v_.end(); ++it) {
        const std::string& key = it.key();
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
        std::string what = "unknown key";
        if (auto hint = closestMatch(key, allowed)) what += " (did you mean '" + *hint + "'?)";
        JsonField(it.value(), file_, ptr_ + "/" + escapePointer(key), text_).fail(what);
    }
}

void JsonField::requireArray(size_t minSize) const {
    if (!v_.is_array()) fail("expected an array, found " + describeJson(v_));
    if (v_.size() < minSize)
        fail("expected at least " + std::to_string(minSize) + (minSize == 1 ? " element" : " elements") +
             ", found " + std::to_string(v_.size()));
}

std::string JsonField::asString() const {
    if (!v_.is_string()) fail("expected a string, found " + describeJson(v_));
    return v_.get<std::string>();
}

double JsonField::asNumber() const {
    if (!v_.is_number()) fail("expected a number, found " + describeJson(v_));
    const double d = v_.get<double>();
    if (!std::isfinite(d)) fail("number out of range: " + v_.dump());
    return d;
}

float JsonField::asFloat() const {
    const double d = asNumber();
    if (std::abs(d) > double(FLT_MAX))
        fail(formatNumber(d) + " is too large: values are used in single precision, which holds up to ±" +
             formatNumber(double(FLT_MAX)));
    return float(d);
}

long long JsonField::asInteger() const {
    if (v_.is_number_integer()) return v_.get<long long>();
    if (v_.is_number_float()) {
        const double d = v_.get<double>();
        if (std::floor(d) == d && std::abs(d) < 9e15) return (long long)d;
    }
    fail("expected an integer, found " + describeJson(v_));
}

bool JsonField::asBool() const {
    if (!v_.is_boolean()) fail("expected true or false, found " + describeJson(v_));
    return v_.get<bool>();
}

Vec3 JsonField::asVec3() const {
    if (!v_.is_array() || v_.size() != 3)
        fail("expected an array of three numbers, found " + describeJson(v_));
    Vec3 r;
    for (int i = 0; i < 3; ++i) r[i] = at(size_t(i)).asFloat();
    return r;
}

Vec3 JsonField::asScalarOrVec3() const {
    if (v_.is_number()) return Vec3(asFloat());
    if (!v_.is_array() || v_.size() != 3)
        fail("expected a number or an array of three numbers, found " + describeJson(v_));
    return asVec3();
}

double JsonField::number(const char* key, double fallback, double lo, double hi) const {
    if (!has(key)) return fallback;
    const JsonField f = (*this)[key];
    const double v = f.asNumber();
    if (!(v >= lo && v <= hi)) f.fail("must be " + range(lo, hi) + ", found " + formatNumber(v));
    return v;
}

double JsonField::requiredNumber(const char* key, double lo, double hi) const {
    if (!has(key)) fail(std::string("missing required key '") + key + "'");
    return number(key, 0.0, lo, hi);
}

long long JsonField::integer(const char* key, long long fallback, long long lo, long long hi) const {
    if (!has(key)) return fallback;
    const JsonField f = (*this)[key];
    const long long v = f.asInteger();
    if (v < lo || v > hi) f.fail("must be " + range(double(lo), double(hi)) + ", found " + std::to_string(v));
    return v;
}

Vec3 JsonField::vec3(const char* key, const Vec3& fallback) const {
    return has(key) ? (*this)[key].asVec3() : fallback;
}

Vec3 JsonField::requiredVec3(const char* key) const {
    if (!has(key)) fail(std::string("missing required key '") + key + "'");
    return (*this)[key].asVec3();
}

std::string JsonField::requiredString(const char* key) const {
    if (!has(key)) fail(std::string("missing required key '") + key + "'");
    return (*this)[key].asString();
}

}  // namespace envy
