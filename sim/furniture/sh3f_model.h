#pragma once
/// @file
/// @brief Loads one catalogue model (OBJ + MTL + textures inside a .sh3f zip) with assimp and
/// normalises it to the furniture cache's frame (see FurnitureModel).
#include <functional>
#include <string>

#include "sim/furniture/catalogue.h"
#include "sim/furniture/model.h"

namespace toponav::sim {

class ZipArchive;

/// @brief Stores a texture image's bytes (as found in the zip) and returns its key.
using TextureSink = std::function<std::string(const std::string& image_bytes, const std::string& name)>;

/// @brief The model of catalogue entry `e`, read from `zip`: Sweet Home 3D's modelRotation
/// applied, its y-up OBJ frame turned to z-up with the front (+z in Sweet Home 3D) facing +y,
/// then scaled into the unit box (the catalogue size is recorded, not applied). Materials keep
/// the MTL diffuse colours; mostly transparent ones (glass, d < 0.5) are dropped, since
/// the renderer has no transparency and an opaque pane would hide what is behind it.
/// Not decimated. @throws Error naming the zip and the entry when the OBJ cannot be read
FurnitureModel load_sh3f_model(const ZipArchive& zip, const CatalogueEntry& e, const TextureSink& textures);

}  // namespace toponav::sim
