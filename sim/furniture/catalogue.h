#pragma once
/// @file
/// @brief Sweet Home 3D furniture catalogues: the entries of `PluginFurnitureCatalog.properties`
/// inside a .sh3f zip (Debian's sweethome3d-furniture installs five in
/// /usr/share/sweethome3d/furniture).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace toponav::sim {

/// @brief One piece of furniture of a catalogue (the keys `<key>#<n>` of entry n).
struct CatalogueEntry {
  std::string id;          //!< `id#n`, unique across catalogues, e.g. "Blend Swap CC-0#bed1"
  std::string name;        //!< e.g. "Bed"
  std::string category;    //!< e.g. "Bedroom"
  std::string model;       //!< zip entry of the OBJ, without the leading '/'
  double width = 0.0;      //!< m (the file's cm / 100), along the model's x
  double depth = 0.0;      //!< m, along the model's z (front to back)
  double height = 0.0;     //!< m, along the model's y (up)
  double elevation = 0.0;  //!< m above the floor (wall-mounted pieces)
  Eigen::Matrix3d model_rotation = Eigen::Matrix3d::Identity();  //!< applied to the OBJ first
  bool door_or_window = false;
  std::string creator;     //!< model author (attribution for CC-BY catalogues)
  std::string catalogue;   //!< file name of the .sh3f holding it
  std::string license;     //!< the catalogue's `license`
};

/// @brief Parses the text of a `PluginFurnitureCatalog.properties` (Java properties: ISO-8859-1,
/// `\uXXXX` escapes, `#`/`!` comments, line continuations). Entries lacking a model or a size
/// are skipped; entries come in the order of their number n.
/// @param catalogue file name recorded in each entry
/// @throws Error naming `catalogue` on a malformed number
std::vector<CatalogueEntry> parse_catalogue_properties(const std::string& text, const std::string& catalogue);

/// @brief The entries of one .sh3f file. @throws Error naming the file
std::vector<CatalogueEntry> read_sh3f_catalogue(const std::filesystem::path& sh3f);

/// @brief The .sh3f files of a folder, sorted by name (deterministic order).
std::vector<std::filesystem::path> catalogue_files(const std::filesystem::path& dir);

}  // namespace toponav::sim
