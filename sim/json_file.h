#pragma once
/// @file
/// @brief Reading and writing the project's JSON files: one-line errors naming the file, and
/// writes that appear whole or not at all (a temp file beside the target, then a rename).
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace toponav::sim {

/// @brief The problem an nlohmann exception names, without its "[json.exception.…] " prefix.
std::string json_problem(const std::exception& e);

/// @brief Parses a JSON file. @throws Error "FILE: cannot open" or "FILE: malformed JSON: …"
nlohmann::json read_json_file(const std::filesystem::path& file);

/// @brief Writes `text` to `file` through a temp file in the same folder and a rename, creating
/// the folder if needed; on failure nothing is left behind and `file` is untouched.
/// @throws Error naming the file
void write_text_atomically(const std::filesystem::path& file, const std::string& text);

/// @brief write_text_atomically of j.dump(indent) and a newline.
void write_json_atomically(const std::filesystem::path& file, const nlohmann::json& j, int indent = 1);

/// @brief The bytes write_json_atomically(file, array, 1) writes for an array of `count`
/// elements, element(i) made one at a time: a long array never exists as one JSON tree.
void write_json_array_atomically(const std::filesystem::path& file, size_t count,
                                 const std::function<nlohmann::json(size_t)>& element);

}  // namespace toponav::sim
