#pragma once
// Limited-memory BFGS directions (Nocedal and Wright, Algorithm 7.4, the two-loop recursion).
#include <deque>
#include <vector>

namespace codt::optimize {

class Lbfgs {
 public:
  explicit Lbfgs(int history) : history_(history) {}
  /// -H g, with H the inverse Hessian approximation of the stored pairs (the identity scaled by
  /// s·y / y·y of the newest pair; the identity when there is none).
  std::vector<double> direction(const std::vector<double>& g) const;
  /// direction(g) when it is a descent direction (·g < 0); otherwise the history is dropped and -g
  /// returned, the steepest descent.
  std::vector<double> descent_direction(const std::vector<double>& g);
  /// Stores the pair (s, y) = (x_{k+1} - x_k, g_{k+1} - g_k) when s·y > 0 (curvature condition).
  void update(const std::vector<double>& s, const std::vector<double>& y);
  void reset() { pairs_.clear(); }
  bool empty() const { return pairs_.empty(); }

 private:
  struct Pair {
    std::vector<double> s, y;
    double rho;
  };
  int history_;
  std::deque<Pair> pairs_;
};

}  // namespace codt::optimize
