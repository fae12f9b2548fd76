#include "engine/result_spill.h"

#include <cstdio>
#include <cstring>
#include <string>

#include "core/bytes.h"
#include "sim/error.h"

namespace toponav::engine {
namespace {

std::string short_entry(size_t) { return "truncated entry in the run's spill file"; }

}  // namespace

ResultSpill::ResultSpill(std::filesystem::path file, size_t slots) : file_(std::move(file)), records_(slots) {
  f_ = std::fopen(file_.c_str(), "w+b");
  if (!f_) throw sim::Error(file_.string(), std::string("cannot create: ") + std::strerror(errno));
}

ResultSpill::~ResultSpill() { remove(); }

void ResultSpill::remove() {
  std::lock_guard<std::mutex> lock(mu_);
  if (!f_) return;
  std::fclose(f_);
  f_ = nullptr;
  std::error_code ec;
  std::filesystem::remove(file_, ec);
}

void ResultSpill::put(size_t slot, const ResultEntry& e) {
  std::string b;
  put_string(b, e.instr_id);
  put_bytes(b, (e.object_goal ? 1u : 0u) | (e.pred_obj_id ? 2u : 0u));
  put_bytes(b, static_cast<uint32_t>(e.pred_obj_id.value_or(0)));
  put_bytes(b, static_cast<uint32_t>(e.trajectory.size()));
  for (const TrajectoryPoint& p : e.trajectory) {
    put_string(b, p.viewpoint);
    put_bytes(b, p.heading);
    put_bytes(b, p.elevation);
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (slot >= records_.size())
    throw sim::Error(file_.string(), "entry " + std::to_string(slot) + " beyond the run's " + std::to_string(records_.size()));
  if (records_[slot].set) throw sim::Error(file_.string(), "entry " + std::to_string(slot) + " stored twice");
  if (!f_) throw sim::Error(file_.string(), "the run's spill file is closed");
  if (std::fseek(f_, static_cast<long>(end_), SEEK_SET) != 0 || std::fwrite(b.data(), 1, b.size(), f_) != b.size())
    throw sim::Error(file_.string(), std::string("write failed: ") + std::strerror(errno));
  records_[slot] = {end_, b.size(), true};
  end_ += b.size();
}

ResultEntry ResultSpill::get(size_t slot) const {
  std::string b;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (slot >= records_.size() || !records_[slot].set) throw sim::Error(file_.string(), "no entry " + std::to_string(slot));
    const Record& r = records_[slot];
    b.resize(r.size);
    if (!f_) throw sim::Error(file_.string(), "the run's spill file is closed");
    if (std::fflush(f_) != 0 || std::fseek(f_, static_cast<long>(r.offset), SEEK_SET) != 0 ||
        std::fread(b.data(), 1, b.size(), f_) != b.size())
      throw sim::Error(file_.string(), std::string("read failed: ") + std::strerror(errno));
  }
  const std::string where = file_.string();
  ByteReader in(b, 0, b.size(), where, short_entry);
  ResultEntry e;
  e.instr_id = in.str();
  const uint32_t flags = in.get<uint32_t>();
  const auto pred = static_cast<int>(in.get<uint32_t>());
  e.object_goal = flags & 1u;
  if (flags & 2u) e.pred_obj_id = pred;
  const uint32_t n = in.get<uint32_t>();
  e.trajectory.resize(n);
  for (TrajectoryPoint& p : e.trajectory) {
    p.viewpoint = in.str();
    p.heading = in.get<double>();
    p.elevation = in.get<double>();
  }
  return e;
}

}  // namespace toponav::engine
