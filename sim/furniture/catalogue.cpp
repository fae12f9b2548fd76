#include "sim/furniture/catalogue.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>

#include "sim/error.h"
#include "sim/furniture/zip_archive.h"

namespace toponav::sim {
namespace {

void append_utf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

/// Logical lines of a properties file: continuations joined, comments and blanks dropped.
std::vector<std::string> logical_lines(const std::string& text) {
  std::vector<std::string> out;
  std::string line, acc;
  std::istringstream in(text);
  bool continuing = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t s = line.find_first_not_of(" \t\f");
    if (s == std::string::npos) line.clear(); else line = line.substr(s);
    if (!continuing && (line.empty() || line[0] == '#' || line[0] == '!')) continue;
    size_t backslashes = 0;
    while (backslashes < line.size() && line[line.size() - 1 - backslashes] == '\\') ++backslashes;
    continuing = backslashes % 2 == 1;
    if (continuing) line.pop_back();
    acc += line;
    if (!continuing) {
      out.push_back(acc);
      acc.clear();
    }
  }
  if (!acc.empty()) out.push_back(acc);
  return out;
}

/// Unescapes a key or value; bytes >= 0x80 are ISO-8859-1 code points.
std::string unescape(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c != '\\' || i + 1 == s.size()) {
      append_utf8(out, c);
      continue;
    }
    const char e = s[++i];
    if (e == 'u' && i + 4 < s.size()) {
      const std::string hex = s.substr(i + 1, 4);
      char* end = nullptr;
      const unsigned long cp = std::strtoul(hex.c_str(), &end, 16);
      if (hex.size() == 4 && end == hex.c_str() + 4) {
        append_utf8(out, static_cast<unsigned>(cp));
        i += 4;
        continue;
      }
      out += 'u';
    } else if (e == 't') out += '\t';
    else if (e == 'n') out += '\n';
    else if (e == 'r') out += '\r';
    else if (e == 'f') out += '\f';
    else append_utf8(out, static_cast<unsigned char>(e));
  }
  return out;
}

/// Splits "key = value" / "key: value" / "key value" at the first unescaped separator.
std::pair<std::string, std::string> split_key(const std::string& line) {
  size_t i = 0;
  for (; i < line.size(); ++i) {
    if (line[i] == '\\') { ++i; continue; }
    if (line[i] == '=' || line[i] == ':' || line[i] == ' ' || line[i] == '\t') break;
  }
  std::string key = line.substr(0, i);
  size_t v = i;
  while (v < line.size() && (line[v] == ' ' || line[v] == '\t')) ++v;
  if (v < line.size() && (line[v] == '=' || line[v] == ':')) ++v;
  while (v < line.size() && (line[v] == ' ' || line[v] == '\t')) ++v;
  return {unescape(key), unescape(line.substr(std::min(v, line.size())))};
}

double parse_number(const std::string& s, const std::string& what, const std::string& catalogue) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) throw Error(catalogue, what + ": not a number '" + s + "'");
  return x;
}

}  // namespace

std::vector<CatalogueEntry> parse_catalogue_properties(const std::string& text, const std::string& catalogue) {
  std::map<int, std::map<std::string, std::string>> by_index;  // ordered by n
  std::string license;
  for (const std::string& line : logical_lines(text)) {
    const auto [key, value] = split_key(line);
    const size_t hash = key.rfind('#');
    if (hash == std::string::npos) {
      if (key == "license") license = value;
      continue;
    }
    const std::string idx = key.substr(hash + 1);
    if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || idx.size() > 6) continue;
    by_index[std::stoi(idx)][key.substr(0, hash)] = value;
  }
  std::vector<CatalogueEntry> out;
  for (const auto& entry : by_index) {
    const int n = entry.first;
    const auto& kv = entry.second;  // not a structured binding: clang 14 cannot capture those
    auto get = [&](const char* k) {
      const auto it = kv.find(k);
      return it == kv.end() ? std::string() : it->second;
    };
    if (get("model").empty() || get("width").empty() || get("depth").empty() || get("height").empty()) continue;
    const std::string at = "entry " + std::to_string(n);
    CatalogueEntry e;
    e.id = get("id").empty() ? catalogue + "#" + std::to_string(n) : get("id");
    e.name = get("name");
    e.category = get("category");
    e.model = get("model");
    if (!e.model.empty() && e.model[0] == '/') e.model.erase(0, 1);
    e.width = parse_number(get("width"), at + " width", catalogue) / 100.0;
    e.depth = parse_number(get("depth"), at + " depth", catalogue) / 100.0;
    e.height = parse_number(get("height"), at + " height", catalogue) / 100.0;
    if (!get("elevation").empty()) e.elevation = parse_number(get("elevation"), at + " elevation", catalogue) / 100.0;
    if (const std::string r = get("modelRotation"); !r.empty()) {
      std::istringstream in(r);
      for (int i = 0; i < 9; ++i) {
        std::string x;
        if (!(in >> x)) throw Error(catalogue, at + " modelRotation: expected 9 numbers");
        e.model_rotation(i / 3, i % 3) = parse_number(x, at + " modelRotation", catalogue);
      }
    }
    e.door_or_window = get("doorOrWindow") == "true";
    e.creator = get("creator");
    e.catalogue = catalogue;
    e.license = license;
    out.push_back(e);
  }
  return out;
}

std::vector<CatalogueEntry> read_sh3f_catalogue(const std::filesystem::path& sh3f) {
  const ZipArchive zip(sh3f);
  return parse_catalogue_properties(zip.read("PluginFurnitureCatalog.properties"), sh3f.filename().string());
}

std::vector<std::filesystem::path> catalogue_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".sh3f") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace toponav::sim
