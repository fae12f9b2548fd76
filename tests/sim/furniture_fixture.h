#pragma once
// The fixture furniture (tests/resources/furniture, made by scripts/make-furniture-fixture.py) that
// library-level tests furnish from, passed explicitly: sim reads no environment. The CLI tests reach
// the same catalogue and cache through the app's one environment read (TOPONAV_TEST_FURNITURE_ENV
// in tests/CMakeLists.txt, built from the same paths as the definitions used here).
#include <filesystem>

#include "sim/furniture/library.h"
#include "sim/furniture/table.h"

namespace toponav::test {

/// The fixture catalogue, the tests' cache in the build tree, the shipped furniture table.
inline sim::FurnitureConfig fixture_furniture_config() {
  sim::FurnitureConfig c;
  c.catalogue = TOPONAV_TEST_FURNITURE_CATALOGUE;
  c.cache = TOPONAV_TEST_FURNITURE_CACHE;
  c.table = std::filesystem::path(TOPONAV_SOURCE_DIR) / "resources" / "furniture_classes.json";
  return c;
}

/// The shipped furniture table.
inline const sim::FurnitureTable& shipped_furniture_table() {
  static const sim::FurnitureTable t = sim::load_furniture_table(fixture_furniture_config().table);
  return t;
}

/// The library of fixture_furniture_config(), loaded once per test process.
inline const sim::FurnitureLibrary& fixture_furniture() {
  static const sim::FurnitureLibrary lib = sim::FurnitureLibrary::load(fixture_furniture_config());
  return lib;
}

}  // namespace toponav::test
