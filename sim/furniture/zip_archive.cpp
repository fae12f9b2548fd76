#include "sim/furniture/zip_archive.h"

#include <zip.h>

#include <algorithm>

#include "sim/error.h"

namespace toponav::sim {

struct ZipArchive::Impl {
  zip_t* zip = nullptr;
  ~Impl() {
    if (zip) zip_discard(zip);  // read-only: nothing to write back
  }
};

ZipArchive::ZipArchive(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()), path_(file) {
  int err = 0;
  impl_->zip = zip_open(file.c_str(), ZIP_RDONLY, &err);
  if (!impl_->zip) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, err);
    const std::string msg = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    throw Error(file.string(), "cannot open zip: " + msg);
  }
  const zip_int64_t n = zip_get_num_entries(impl_->zip, 0);
  for (zip_int64_t i = 0; i < n; ++i)
    if (const char* name = zip_get_name(impl_->zip, static_cast<zip_uint64_t>(i), ZIP_FL_ENC_GUESS)) names_.emplace_back(name);
}

ZipArchive::~ZipArchive() = default;

bool ZipArchive::contains(const std::string& name) const {
  return zip_name_locate(impl_->zip, name.c_str(), 0) >= 0;
}

std::string ZipArchive::read(const std::string& name) const {
  zip_stat_t st;
  if (zip_stat(impl_->zip, name.c_str(), 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE))
    throw Error(path_.string(), "no entry " + name);
  zip_file_t* f = zip_fopen(impl_->zip, name.c_str(), 0);
  if (!f) throw Error(path_.string(), "cannot open entry " + name);
  std::string out(static_cast<size_t>(st.size), '\0');
  const zip_int64_t got = out.empty() ? 0 : zip_fread(f, out.data(), out.size());
  zip_fclose(f);
  if (got != static_cast<zip_int64_t>(out.size())) throw Error(path_.string(), "cannot read entry " + name);
  return out;
}

}  // namespace toponav::sim
