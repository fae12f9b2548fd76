#pragma once
/// @file
/// @brief Differentiable operations on feature matrices: products, sums, activations, slicing.
///
/// Matrices are Tensors seen through `Tensor::mat()` ([leading dims, last dim]).
#include <vector>

#include "models/autograd.h"

namespace toponav::models {

/// [M, K] · [K, N] → [M, N].
Var matmul(const Var& a, const Var& b);
/// [M, N] → [N, M].
Var transpose(const Var& a);
/// Elementwise a + b (same shape).
Var add(const Var& a, const Var& b);
/// Elementwise a − b (same shape).
Var sub(const Var& a, const Var& b);
/// Elementwise a ⊙ b (same shape).
Var mul(const Var& a, const Var& b);
/// [M, N] + row vector [N] broadcast over rows (biases).
Var add_row(const Var& a, const Var& row);
/// s · a.
Var scale(const Var& a, float s);
/// 1 − a (gates).
Var one_minus(const Var& a);
Var relu(const Var& a);
Var sigmoid(const Var& a);
Var tanh(const Var& a);
/// Softmax over each row of [M, N].
Var softmax_rows(const Var& a);
/// Columns [begin, begin + count) of [M, N].
Var slice_cols(const Var& a, int begin, int count);
/// Rows [begin, begin + count) of [M, N] (e.g. the part of a weight that multiplies part of an input).
Var slice_rows(const Var& a, int begin, int count);
/// Side-by-side concatenation of matrices with the same number of rows.
Var concat_cols(const std::vector<Var>& parts);
/// Same data, new shape (sizes must agree).
Var reshape(const Var& a, Shape shape);
/// Sum of all elements → [1].
Var sum(const Var& a);
/// Mean of all elements → [1].
Var mean(const Var& a);

/// Rows idx[k] of [M, N] → [idx.size(), N]; gradients of repeated rows add up.
Var gather_rows(const Var& a, std::vector<int> idx);
/// Row e of [E, N] added into row idx[e] of a zero [rows, N] (segment sums, message aggregation).
Var scatter_add_rows(const Var& a, std::vector<int> idx, int rows);
/// x W + b (x [M, K], W [K, N], b [N]) in fixed blocks of kLinearBlockRows rows spread over
/// parallel_for; the weight gradient sums the blocks' products in block order, so the bytes are
/// the same for every thread count. For the large edge batches of graph networks.
Var linear_blocked(const Var& x, const Var& weight, const Var& bias);
inline constexpr int kLinearBlockRows = 256;

}  // namespace toponav::models
