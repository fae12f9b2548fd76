#pragma once
/// @file
/// @brief Texture images by key (Material::texture), decoded once per store.
///
/// A store is an explicit input, never a process-wide one: a FurnitureLibrary owns the store of
/// its cache root and sets it on every mesh it furnishes (TriangleMesh::textures); load_building
/// sets the store its caller passes. The renderer reads the mesh's store, so the simulator and
/// the engine render textures without knowing where they live.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace toponav::sim {

/// @brief A decoded texture: RGB8 as stored in the file (sRGB), rows top first.
struct TextureImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  //!< width × height × 3 bytes, R, G, B
  const uint8_t* pixel(int x, int y) const { return &rgb[3 * (static_cast<size_t>(y) * width + x)]; }
};

/// @brief Resolves texture keys to files and decodes each file once (OpenCV imgcodecs).
///
/// Keys: "furniture/<name>" → <furniture cache root>/textures/<name> (the cache's textures, see
/// furniture_cache.h); an absolute path → that file. Thread-safe; images stay valid for the
/// store's lifetime.
class TextureStore {
 public:
  /// @param furniture_root the furniture cache root that "furniture/" keys live in ("" = none)
  explicit TextureStore(std::filesystem::path furniture_root);

  /// @brief The image of `key`, or nullptr when the key is empty, its file is missing or does not
  /// decode (a warning is printed once per key: the renderer then shades with the albedo).
  const TextureImage* find(const std::string& key);

  /// @brief The file a key names ("" when the key is of no known kind).
  std::filesystem::path file_of(const std::string& key) const;

 private:
  std::filesystem::path furniture_root_;
  std::mutex mu_;
  std::map<std::string, std::unique_ptr<TextureImage>> images_;  //!< nullptr: tried and failed
};

}  // namespace toponav::sim
