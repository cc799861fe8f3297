// Where a JSON pointer's value starts in the document's text, so that a loader's semantic
// errors ("/objects/2/keyframes/1/frame: frames must increase") can say line:column too,
// as its syntax errors do. The text has already been parsed, so the scan trusts it. It
// skips // and /* */ comments, which graph files may hold (nodes/graph_file.h).
#include <nlohmann/json.hpp>

#include "core/scene/json_check.h"

namespace envy {
namespace {

/// The index just past the comment starting at \p i, or \p i if none starts there.
size_t skipComment(std::string_view t, size_t i) {
    if (i + 1 >= t.size() || t[i] != '/') return i;
    if (t[i + 1] == '/') {
        const size_t end = t.find('\n', i);
        return end == std::string_view::npos ? t.size() : end + 1;
    }
    if (t[i + 1] == '*') {
        const size_t end = t.find("*/", i + 2);
        return end == std::string_view::npos ? t.size() : end + 2;
    }
    return i;
}

size_t skipSpace(std::string_view t, size_t i) {
    for (;;) {
        while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) ++i;
        const size_t after = skipComment(t, i);
        if (after == i) return i;
        i = after;
    }
}

/// The index just past the string literal starting at \p i (t[i] == '"').
size_t skipString(std::string_view t, size_t i) {
    for (++i; i < t.size(); ++i) {
        if (t[i] == '\\') ++i;
        else if (t[i] == '"') return i + 1;
    }
    return t.size();
}

/// The index just past the value starting at \p i.
size_t skipValue(std::string_view t, size_t i) {
    if (i >= t.size()) return i;
    if (t[i] == '"') return skipString(t, i);
    if (t[i] == '{' || t[i] == '[') {
        int depth = 0;
        for (; i < t.size(); ++i) {
            if (t[i] == '"') {
                i = skipString(t, i) - 1;
            } else if (const size_t after = skipComment(t, i); after != i) {
                i = after - 1;
            } else if (t[i] == '{' || t[i] == '[') {
                ++depth;
            } else if (t[i] == '}' || t[i] == ']') {
                if (--depth == 0) return i + 1;
            }
        }
        return t.size();
    }
    while (i < t.size() && t[i] != ',' && t[i] != '}' && t[i] != ']' && t[i] != ' ' && t[i] != '\n' &&
           t[i] != '\r' && t[i] != '\t' && t[i] != '/')
        ++i;
    return i;
}

/// RFC 6901: "~1" → "/", "~0" → "~".
std::string unescapeToken(std::string_view token) {
    std::string out;
    for (size_t i = 0; i < token.size(); ++i) {
        if (token[i] == '~' && i + 1 < token.size()) {
            out += token[i + 1] == '1' ? '/' : '~';
            ++i;
        } else {
            out += token[i];
        }
    }
    return out;
}

/// The value of member \p key of the object at \p i, or npos.
size_t memberValue(std::string_view t, size_t i, const std::string& key) {
    i = skipSpace(t, i + 1);
    while (i < t.size() && t[i] == '"') {
        const size_t end = skipString(t, i);
        // Keys with escapes compare decoded; the literal is valid JSON, so parsing it is safe.
        const std::string name = nlohmann::json::parse(t.substr(i, end - i)).get<std::string>();
        i = skipSpace(t, end);
        if (i >= t.size() || t[i] != ':') return std::string_view::npos;
        i = skipSpace(t, i + 1);
        if (name == key) return i;
        i = skipSpace(t, skipValue(t, i));
        if (i < t.size() && t[i] == ',') i = skipSpace(t, i + 1);
    }
    return std::string_view::npos;
}

/// Element \p index of the array at \p i, or npos.
size_t elementValue(std::string_view t, size_t i, size_t index) {
    i = skipSpace(t, i + 1);
    for (size_t n = 0; i < t.size() && t[i] != ']'; ++n) {
        if (n == index) return i;
        i = skipSpace(t, skipValue(t, i));
        if (i < t.size() && t[i] == ',') i = skipSpace(t, i + 1);
    }
    return std::string_view::npos;
}

}  // namespace

std::optional<size_t> jsonPointerOffset(std::string_view text, std::string_view pointer) {
    size_t at = skipSpace(text, 0);
    size_t from = pointer.empty() || pointer == "/" ? pointer.size() : 0;
    while (from < pointer.size()) {
        if (pointer[from] != '/' || at >= text.size()) return std::nullopt;
        const size_t next = std::min(pointer.find('/', from + 1), pointer.size());
        const std::string token = unescapeToken(pointer.substr(from + 1, next - from - 1));
        if (text[at] == '{') {
            at = memberValue(text, at, token);
        } else if (text[at] == '[') {
            if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
            at = elementValue(text, at, std::stoul(token));
        } else {
            return std::nullopt;
        }
        if (at == std::string_view::npos) return std::nullopt;
        from = next;
    }
    return at;
}

}  // namespace envy
