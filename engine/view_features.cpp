#include "engine/view_features.h"

#include <algorithm>
#include <cmath>

#include "models/error.h"

namespace toponav::engine {

double column_heading(double x, int cols) { return (x + 0.5) / cols * 2.0 * M_PI - M_PI; }

namespace {

/// Normalised Gaussian weights over the map's columns around `heading`.
std::vector<double> column_weights(int cols, double heading, double sigma_deg) {
  const double s = sigma_deg * M_PI / 180.0;
  std::vector<double> w(static_cast<size_t>(cols));
  double sum = 0.0;
  for (int x = 0; x < cols; ++x) {
    const double d = std::remainder(column_heading(x, cols) - heading, 2.0 * M_PI);
    w[static_cast<size_t>(x)] = std::exp(-d * d / (2.0 * s * s));
    sum += w[static_cast<size_t>(x)];
  }
  for (double& v : w) v /= sum;
  return w;
}

/// Σ_x w_x · mean over rows [y0, y1) of channel c.
void pool(const FeatureMap& m, const std::vector<double>& w, int y0, int y1, float* out) {
  for (int c = 0; c < m.channels; ++c) {
    double s = 0.0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < m.cols; ++x) s += w[static_cast<size_t>(x)] * m.at(c, y, x);
    out[c] = static_cast<float>(s / (y1 - y0));
  }
}

void check_map(const FeatureMap& m) {
  if (m.channels < 1 || m.rows < 2 || m.cols < 1 || m.data.size() != static_cast<size_t>(m.channels) * m.rows * m.cols)
    throw models::Error("view features", "feature map " + std::to_string(m.channels) + "x" + std::to_string(m.rows) + "x" +
                                             std::to_string(m.cols) + " needs at least 2 rows and matching data");
}

}  // namespace

void view_row(const FeatureMap& m, const FeatureMap& fine, double heading, double elevation, double distance, float* row) {
  view_row(m, heading, elevation, distance, row);
  check_map(fine);
  const std::vector<double> w = column_weights(fine.cols, heading, kViewFineSigmaDeg);
  float* out = row + view_row_dim(m.channels);
  pool(fine, w, 0, fine.rows / 2, out);
  pool(fine, w, fine.rows / 2, fine.rows, out + fine.channels);
}

void view_row(const FeatureMap& m, double heading, double elevation, double distance, float* row) {
  check_map(m);
  if (!std::isfinite(heading) || !std::isfinite(elevation) || !std::isfinite(distance))
    throw models::Error("view features", "candidate heading, elevation and distance must be finite");
  const int F = m.channels, half = m.rows / 2;
  const std::vector<double> narrow = column_weights(m.cols, heading, kViewNarrowSigmaDeg);
  const std::vector<double> wide = column_weights(m.cols, heading, kViewWideSigmaDeg);
  const std::vector<double> flat(static_cast<size_t>(m.cols), 1.0 / m.cols);
  pool(m, narrow, 0, half, row);
  pool(m, narrow, half, m.rows, row + F);
  pool(m, wide, 0, m.rows, row + 2 * F);
  pool(m, flat, 0, m.rows, row + 3 * F);
  row[4 * F] = static_cast<float>(std::clamp(distance / kViewDistanceScale, 0.0, 2.0));
  row[4 * F + 1] = static_cast<float>(elevation);
}

std::vector<float> view_row(const FeatureMap& m, double heading, double elevation, double distance) {
  std::vector<float> row(static_cast<size_t>(view_row_dim(m.channels)));
  view_row(m, heading, elevation, distance, row.data());
  return row;
}

}  // namespace toponav::engine
