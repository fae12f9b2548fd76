#pragma once
/// @file
/// @brief The versioned weight file: named float tensors with shapes, size and CRC-32 checked.
///
/// Layout (little-endian):
///   "TOPONAVW" (8 bytes) · u32 version (= 1) · u64 total file size in bytes · u32 tensor count ·
///   per tensor { u32 name length · name bytes · u32 rank · rank × i32 dims · f32 values } ·
///   u32 CRC-32 (zlib) of every preceding byte.
/// Every failure throws models::Error with one line naming the file and what differs.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "models/autograd.h"

namespace toponav::models {

constexpr char kWeightMagic[9] = "TOPONAVW";
constexpr uint32_t kWeightVersion = 1;

using NamedTensors = std::vector<std::pair<std::string, Tensor>>;

/// Writes the parameters' values atomically (a temporary file beside `path`, then rename).
void save_weights(const std::filesystem::path& path, const NamedParams& params);
/// Reads and checks a weight file (size, magic, version, checksum), in file order.
NamedTensors read_weights(const std::filesystem::path& path);
/// The CRC-32 stored at the end of a (fully checked) weight file: a fingerprint of its contents.
uint32_t weights_checksum(const std::filesystem::path& path);
/// The file as slot names and metrics.json name it: "<file name> <checksum, 8 hex digits>", so runs
/// of other weights under the same name are told apart.
std::string weights_label(const std::filesystem::path& path);
/// Reads a weight file into `params`: the file must hold exactly these names with these shapes.
void load_weights(const std::filesystem::path& path, const NamedParams& params);

/// Number of weights and biases of an MLP of these layer widths (in, hidden..., out), as a double
/// (so a hostile width cannot overflow it).
double mlp_parameter_count(const std::vector<double>& widths);
/// @brief Throws Error ("<path>: ...", one line) when an architecture read from a file's own
/// numbers declares more values than the file's tensors hold: checked before the network is
/// built, so a small file cannot make a loader allocate gigabytes.
void check_declared_values(const NamedTensors& file, double declared, const std::filesystem::path& path);

/// A checksum as a [2] tensor of two exactly representable floats (16 bits each): how a weight
/// file records the weight file it depends on (e.g. "features_of": the room classifier).
Tensor checksum_tensor(uint32_t crc);
/// Inverse of checksum_tensor. @throws Error "<path>: ..." when `t` is not one.
uint32_t checksum_from_tensor(const Tensor& t, const std::filesystem::path& path);
/// @brief Throws Error ("<file>: ...", one line) when `source` is set and `classifier_file`'s
/// checksum is not it: `file` was trained on another room classifier's features.
void check_feature_source(std::optional<uint32_t> source, const std::filesystem::path& file,
                          const std::filesystem::path& classifier_file);

}  // namespace toponav::models
