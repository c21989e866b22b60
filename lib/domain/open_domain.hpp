#pragma once
// One entry point from the command line's input description to a domain oracle.
#include <memory>
#include <string>
#include <vector>

#include "domain/domain.hpp"

namespace codt::domain {

struct DomainSource {
  std::string path;        ///< a surface (.stl .off .obj .ply) or a 2D boundary (.xy); empty for an expression
  std::string expression;  ///< implicit: inside where expression < 0
  std::vector<double> box; ///< with an expression: 4 numbers (2D) or 6 (3D)
  int grid_cells = 0;      ///< polygonization resolution of implicit domains (0: default)
};

/// Opens the domain; throws codt::Error with one line on any bad input. `allow_invalid` keeps a
/// surface that does not bound a volume (for `codt check`, which reports what is wrong with it).
std::unique_ptr<Domain> open_domain(const DomainSource& source, bool allow_invalid = false);

}  // namespace codt::domain
