#pragma once
/// @file
/// @brief Tensor: a dense float array with a shape, viewed through Eigen maps.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace toponav::models {

/// Row-major float matrix, the layout of every Tensor seen as [rows, cols].
using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixMap = Eigen::Map<Matrix>;
using ConstMatrixMap = Eigen::Map<const Matrix>;
using Shape = std::vector<int>;

/// @brief A contiguous row-major float array with a shape (rank 1–4 in practice).
///
/// Images are [N, C, H, W]; feature batches are [N, D]. `mat()` views the data as a matrix whose
/// last dimension is the columns, so a Linear layer applies to any leading shape.
struct Tensor {
  Shape shape;
  std::vector<float> data;

  Tensor() = default;
  explicit Tensor(Shape s, float fill = 0.0f);
  static Tensor from(Shape s, std::vector<float> values);

  int rank() const { return static_cast<int>(shape.size()); }
  int dim(int i) const { return shape[static_cast<size_t>(i < 0 ? rank() + i : i)]; }
  size_t size() const { return data.size(); }
  float& operator[](size_t i) { return data[i]; }
  float operator[](size_t i) const { return data[i]; }

  /// [product of leading dims, last dim] view.
  MatrixMap mat();
  ConstMatrixMap mat() const;
  /// [rows, cols] view; rows * cols must equal size().
  MatrixMap mat(int rows, int cols);
  ConstMatrixMap mat(int rows, int cols) const;
};

/// Number of elements of a shape.
size_t numel(const Shape& s);
/// "[2, 3, 4]".
std::string shape_string(const Shape& s);

}  // namespace toponav::models
