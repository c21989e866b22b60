#include "domain/expression.hpp"

#include <algorithm>
#include <atomic>
#include <muParser.h>
#include <unordered_map>

#include "core/verify.hpp"

namespace codt::domain {

struct Expression::Evaluator {
  mu::Parser parser;
  double vars[3] = {0, 0, 0};
};

namespace {

std::atomic<unsigned long> next_id{1};

// Builds a parser over x, y[, z]; throws codt::Error with what, the message and the column.
void configure(mu::Parser& parser, double* vars, const std::string& text, int dim, const std::string& what) {
  static const char* names[] = {"x", "y", "z"};
  try {
    for (int k = 0; k < dim; ++k) parser.DefineVar(names[k], &vars[k]);
    parser.SetExpr(text);
    parser.Eval();  // forces the parse, so that errors surface here and not in a worker thread
  } catch (mu::Parser::exception_type& e) {
    std::string message = e.GetMsg();
    if (!message.empty() && message.back() == '.') message.pop_back();
    if (const size_t at = message.find(" at position "); at != std::string::npos) message.erase(at);  // we give the column
    const size_t column = std::min<size_t>(e.GetPos(), text.size()) + 1;
    if (dim == 2 && e.GetToken() == "z") message = "the variable z is not defined in a 2D domain (use x and y)";
    CODT_VERIFY(false, what << ": cannot parse \"" << text << "\": " << message << " at column " << column);
  }
}

}  // namespace

Expression::Expression(std::string text, int dim, std::string what)
    : text_(std::move(text)), dim_(dim), what_(std::move(what)), id_(next_id++) {
  CODT_VERIFY(dim == 2 || dim == 3, what_ << ": expressions are in 2 or 3 variables");
  CODT_VERIFY(!text_.empty(), what_ << ": the expression is empty");
  evaluator();  // parse now, on the calling thread
}

Expression::~Expression() = default;

Expression::Evaluator& Expression::evaluator() const {
  thread_local std::unordered_map<unsigned long, std::unique_ptr<Evaluator>> per_thread;
  auto& slot = per_thread[id_];
  if (!slot) {
    slot = std::make_unique<Evaluator>();
    configure(slot->parser, slot->vars, text_, dim_, what_);
  }
  return *slot;
}

double Expression::operator()(const double* x) const {
  Evaluator& e = evaluator();
  for (int k = 0; k < dim_; ++k) e.vars[k] = x[k];
  return e.parser.Eval();
}

void Expression::gradient(const double* x, double h, double* grad) const {
  double p[3] = {x[0], x[1], dim_ == 3 ? x[2] : 0.0};
  for (int k = 0; k < dim_; ++k) {
    p[k] = x[k] + h;
    const double fp = (*this)(p);
    p[k] = x[k] - h;
    const double fm = (*this)(p);
    p[k] = x[k];
    grad[k] = (fp - fm) / (2 * h);
  }
}

}  // namespace codt::domain
