#include "models/autograd.h"

#include <unordered_set>

namespace toponav::models {

Tensor& Node::grad_buffer() {
  if (grad.size() != value.size()) grad = Tensor(value.shape, 0.0f);
  return grad;
}

Var constant(Tensor t) {
  auto n = std::make_shared<Node>();
  n->value = std::move(t);
  return n;
}

Var parameter(Tensor t) {
  auto n = constant(std::move(t));
  n->requires_grad = true;
  return n;
}

Var make_node(Tensor value, std::vector<Var> parents, std::function<void(Node&)> backward_fn) {
  auto n = constant(std::move(value));
  for (const auto& p : parents) n->requires_grad = n->requires_grad || p->requires_grad;
  if (n->requires_grad) {
    n->parents = std::move(parents);
    n->backward_fn = std::move(backward_fn);
  }
  return n;
}

void backward(const Var& loss) {
  // Iterative post-order DFS: a node is emitted after all of its parents.
  std::vector<Node*> order;
  std::unordered_set<Node*> seen;
  std::vector<std::pair<Node*, size_t>> stack{{loss.get(), 0}};
  seen.insert(loss.get());
  while (!stack.empty()) {
    auto& [node, next] = stack.back();
    if (next < node->parents.size()) {
      Node* p = node->parents[next++].get();
      if (p->requires_grad && seen.insert(p).second) stack.emplace_back(p, 0);
    } else {
      order.push_back(node);
      stack.pop_back();
    }
  }
  loss->grad_buffer().data.assign(loss->value.size(), 1.0f);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    if ((*it)->backward_fn && (*it)->grad.size()) (*it)->backward_fn(**it);
}

void append(NamedParams& to, const std::string& prefix, const NamedParams& from) {
  for (const auto& [name, v] : from) to.emplace_back(prefix + name, v);
}

std::vector<Var> values_of(const NamedParams& params) {
  std::vector<Var> out;
  for (const auto& [name, v] : params) out.push_back(v);
  return out;
}

void zero_grad(const std::vector<Var>& params) {
  for (const auto& p : params) p->grad = Tensor();
}

}  // namespace toponav::models
