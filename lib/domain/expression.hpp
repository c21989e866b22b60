#pragma once
// A scalar expression in x, y (and z) parsed by muparser, evaluated safely from many threads.
#include <memory>
#include <string>

namespace codt::domain {

class Expression {
 public:
  /// Parses `text` as a function of x, y (dim = 2) or x, y, z (dim = 3). Throws codt::Error with
  /// the column on a syntax error, an unknown variable or an unknown function. `what` names the
  /// expression in messages (e.g. "--implicit", "sizing.expression").
  Expression(std::string text, int dim, std::string what);
  ~Expression();
  Expression(const Expression&) = delete;
  Expression& operator=(const Expression&) = delete;

  /// f(x) at dim coordinates. Each thread evaluates its own parser copy.
  double operator()(const double* x) const;
  /// Central-difference gradient with step `h`.
  void gradient(const double* x, double h, double* grad) const;

  const std::string& text() const { return text_; }
  int dim() const { return dim_; }

 private:
  struct Evaluator;
  Evaluator& evaluator() const;

  std::string text_;
  int dim_;
  std::string what_;
  unsigned long id_;  ///< unique per instance: keys the per-thread parser copies
};

}  // namespace codt::domain
