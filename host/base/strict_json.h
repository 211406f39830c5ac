// The one JSON reader for scenes, batch manifests and bench suites: parsed in
// document order (ordered_json), with duplicate keys refused (nlohmann would
// keep the last one silently), nesting deeper than kJsonMaxDepth refused while
// parsing (before anything grows), and every error an InputError naming the
// file and the line/column (syntax, depth) or the JSON path (duplicates,
// non-finite numbers). Typed, path-aware reading is base/json_field.h's.
#pragma once
#include <cstddef>
#include <string>
#include <nlohmann/json.hpp>

namespace clshade {

using ojson = nlohmann::ordered_json;

// Arrays and objects open at once. A scene needs 5 (/objects/0/transform/
// rotate), a manifest 6; 64 is generous and keeps a hostile file (100 000
// nested "[") to microseconds and bytes instead of seconds and gigabytes.
inline constexpr int kJsonMaxDepth = 64;

// name: what error messages call the text (usually its path).
ojson parse_strict_json(const std::string& text, const std::string& name);
// Reads and parses a file; a missing or unreadable file is an InputError
// ("<what> not found", "is a directory, not a <what>", ...).
ojson load_strict_json(const std::string& path, const char* what);

// RFC 6901 pointers: "/renders/0/sweep", with "~" and "/" in keys escaped.
std::string json_child(const std::string& path, const std::string& key);
std::string json_child(const std::string& path, std::size_t index);

}  // namespace clshade
