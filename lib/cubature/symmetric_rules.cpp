#include "cubature/symmetric_rules.hpp"
namespace codt::cubature {
std::optional<CubatureRule> symmetric_rule(int, int) { return std::nullopt; }
}
