#pragma once
/// @file
/// @brief Reverse-mode automatic differentiation on a dynamic tape.
///
/// Every operation returns a new node that remembers its parents and how to push its gradient
/// back into them. `backward(loss)` orders the graph topologically and runs those rules in
/// reverse. Nodes that depend on no parameter keep no parents, so inference builds no tape.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "models/tensor.h"

namespace toponav::models {

/// @brief One value in the computation graph.
struct Node {
  Tensor value;
  Tensor grad;                 //!< same shape as value once anything flowed back; empty before
  bool requires_grad = false;  //!< a parameter, or computed from one
  std::vector<std::shared_ptr<Node>> parents;
  std::function<void(Node&)> backward_fn;  //!< adds d(loss)/d(parent) given this->grad

  /// Gradient buffer, allocated as zeros on first use.
  Tensor& grad_buffer();
};
using Var = std::shared_ptr<Node>;

/// A leaf that receives no gradient (inputs, targets).
Var constant(Tensor t);
/// A leaf that receives a gradient (weights).
Var parameter(Tensor t);
/// Result of an operation; keeps parents and rule only when some parent requires a gradient.
Var make_node(Tensor value, std::vector<Var> parents, std::function<void(Node&)> backward_fn);

/// Seeds d(loss)/d(loss) = 1 (loss must have one element) and accumulates into every parameter.
void backward(const Var& loss);

/// Named parameters of a model, in a fixed order (the order of weight files and optimisers).
using NamedParams = std::vector<std::pair<std::string, Var>>;
/// Appends `from` to `to` with `prefix` before each name.
void append(NamedParams& to, const std::string& prefix, const NamedParams& from);
/// The parameters alone.
std::vector<Var> values_of(const NamedParams& params);
/// Clears the gradients of the given parameters.
void zero_grad(const std::vector<Var>& params);

}  // namespace toponav::models
