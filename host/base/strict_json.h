// JSON for the batch manifest and the scenes it merges overrides into: parsed
// in document order (ordered_json, so materials keep their file order), with
// duplicate keys refused — nlohmann would keep the last one silently — and
// every error an InputError naming the file and the line/column or JSON path.
#pragma once
#include <cstddef>
#include <string>
#include <nlohmann/json.hpp>

namespace clshade {

using ojson = nlohmann::ordered_json;

// name: what error messages call the text (usually its path).
ojson parse_strict_json(const std::string& text, const std::string& name);
// Reads and parses a file; a missing or unreadable file is an InputError.
ojson load_strict_json(const std::string& path, const char* what);

// RFC 6901 pointers: "/renders/0/sweep", with "~" and "/" in keys escaped.
std::string json_child(const std::string& path, const std::string& key);
std::string json_child(const std::string& path, std::size_t index);

}  // namespace clshade
