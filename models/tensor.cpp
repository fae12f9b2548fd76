#include "models/tensor.h"

#include <cassert>
#include <functional>
#include <numeric>

namespace toponav::models {

size_t numel(const Shape& s) {
  return std::accumulate(s.begin(), s.end(), size_t{1}, [](size_t a, int d) { return a * static_cast<size_t>(d); });
}

std::string shape_string(const Shape& s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

Tensor::Tensor(Shape s, float fill) : shape(std::move(s)), data(numel(shape), fill) {}

Tensor Tensor::from(Shape s, std::vector<float> values) {
  assert(numel(s) == values.size());
  Tensor t;
  t.shape = std::move(s);
  t.data = std::move(values);
  return t;
}

static int last_dim(const Shape& s) { return s.empty() ? 1 : s.back(); }

MatrixMap Tensor::mat() {
  const int c = last_dim(shape);
  return mat(static_cast<int>(size() / static_cast<size_t>(c)), c);
}
ConstMatrixMap Tensor::mat() const {
  const int c = last_dim(shape);
  return mat(static_cast<int>(size() / static_cast<size_t>(c)), c);
}
MatrixMap Tensor::mat(int rows, int cols) {
  assert(static_cast<size_t>(rows) * static_cast<size_t>(cols) == size());
  return MatrixMap(data.data(), rows, cols);
}
ConstMatrixMap Tensor::mat(int rows, int cols) const {
  assert(static_cast<size_t>(rows) * static_cast<size_t>(cols) == size());
  return ConstMatrixMap(data.data(), rows, cols);
}

}  // namespace toponav::models
