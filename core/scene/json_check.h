#pragma once
/// \file Checked access to a parsed JSON document, for loaders that report every problem
/// as "FILE: /json/pointer: what" (unknown keys with a did-you-mean, wrong types, values
/// out of range). Used by the scene loader; independent of the scene format.
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/util/math.h"

namespace envy {

/// Levenshtein distance (insertions, deletions, substitutions), for did-you-mean hints.
size_t editDistance(std::string_view a, std::string_view b);

/// The closest of \p candidates to \p word if it is close enough to be a likely typo.
std::optional<std::string> closestMatch(std::string_view word, std::span<const std::string_view> candidates);
inline std::optional<std::string> closestMatch(std::string_view word,
                                               std::initializer_list<std::string_view> candidates) {
    return closestMatch(word, std::span<const std::string_view>(candidates.begin(), candidates.size()));
}

/// "file:line:col" of byte offset \p byte (0-based) in \p text; lines and columns 1-based.
std::string lineColumnOf(const std::string& file, const std::string& text, size_t byte);

/// Byte offset in \p text (a JSON document that parses) where the value that \p pointer
/// names starts; nullopt if the document has no such value.
std::optional<size_t> jsonPointerOffset(std::string_view text, std::string_view pointer);

/// Parses \p text, the contents of \p file, and throws envy::Error("FILE:LINE:COL", PREFIX +
/// cause) on a syntax error or on a number beyond a double's range (1e400), instead of
/// nlohmann's internal tag ("[json.exception.out_of_range.406] …") without a place.
/// \p comments allows // and /* */ comments.
nlohmann::json parseJsonText(const std::string& file, const std::string& text, const std::string& prefix = "",
                             bool comments = false);

/// A JSON value together with where it is: the file and its JSON pointer ("" = root), and,
/// when the document's text is known, the line and column its failures report.
class JsonField {
public:
    JsonField(const nlohmann::json& value, std::string file, std::string pointer = "")
        : v_(value), file_(std::move(file)), ptr_(std::move(pointer)) {}
    /// A field of a document parsed from \p text, which must be the text \p value came
    /// from (not, say, an upgraded copy): failures say "FILE:LINE:COL: POINTER".
    JsonField(const nlohmann::json& value, std::string file, std::shared_ptr<const std::string> text)
        : v_(value), file_(std::move(file)), text_(std::move(text)) {}

    const nlohmann::json& value() const { return v_; }
    const std::string& file() const { return file_; }
    /// The JSON pointer, "/" for the root.
    std::string pointer() const { return ptr_.empty() ? "/" : ptr_; }

    /// Throws envy::Error("FILE: POINTER", what), or "FILE:LINE:COL: POINTER" when the text
    /// is known.
    [[noreturn]] void fail(const std::string& what) const;

    bool has(const char* key) const { return v_.contains(key); }
    /// The member \p key (which must exist).
    JsonField operator[](const char* key) const;
    /// Element \p i of an array.
    JsonField at(size_t i) const;

    /// Fails unless the value is an object whose keys are all in \p allowed; an unknown
    /// key is reported at its own pointer with the closest allowed key as a hint.
    void requireObject(std::span<const std::string_view> allowed) const;
    void requireObject(std::initializer_list<std::string_view> allowed) const {
        requireObject(std::span<const std::string_view>(allowed.begin(), allowed.size()));
    }
    /// Fails unless the value is an array (of \p minSize elements or more).
    void requireArray(size_t minSize = 0) const;

    std::string asString() const;
    double asNumber() const;
    /// A number as the single-precision float it is used as: fails if it is beyond
    /// ±3.40282e+38, where it would become infinite (a finite double such as 1e39 is not a
    /// finite float).
    float asFloat() const;
    /// An integer (a float with an integral value such as 256.0 is accepted).
    long long asInteger() const;
    bool asBool() const;
    /// A three-number array (single precision, as asFloat()).
    Vec3 asVec3() const;
    /// A number (all three components equal) or a three-number array.
    Vec3 asScalarOrVec3() const;

    /// Member \p key as a number in [lo, hi], or \p fallback if absent.
    double number(const char* key, double fallback, double lo, double hi) const;
    /// Member \p key as a number in [lo, hi]; fails if absent.
    double requiredNumber(const char* key, double lo, double hi) const;
    /// Member \p key as an integer in [lo, hi], or \p fallback if absent.
    long long integer(const char* key, long long fallback, long long lo, long long hi) const;
    /// Member \p key as a three-number array, or \p fallback if absent.
    Vec3 vec3(const char* key, const Vec3& fallback) const;
    /// Member \p key as a three-number array; fails if absent.
    Vec3 requiredVec3(const char* key) const;
    /// Member \p key as a string; fails if absent.
    std::string requiredString(const char* key) const;

private:
    JsonField(const nlohmann::json& value, std::string file, std::string pointer,
              std::shared_ptr<const std::string> text)
        : v_(value), file_(std::move(file)), ptr_(std::move(pointer)), text_(std::move(text)) {}

    const nlohmann::json& v_;
    std::string file_;
    std::string ptr_;
    std::shared_ptr<const std::string> text_;  // the document's text, if known
};

/// A number as people write it: "1.5", "1e-06", "300" (six significant digits).
std::string formatNumber(double v);

/// RFC 6901 escaping of one JSON-pointer reference token ("~" → "~0", "/" → "~1").
std::string escapePointer(std::string_view key);

/// "an object", "a string", "the number 3"… for "expected X, found Y" messages.
std::string describeJson(const nlohmann::json& v);

}  // namespace envy
