#include "domain/open_domain.hpp"

#include <algorithm>
#include <filesystem>

#include "core/verify.hpp"
#include "domain/implicit_domain.hpp"
#include "domain/polygon_domain.hpp"
#include "domain/surface_domain.hpp"

namespace codt::domain {

std::unique_ptr<Domain> open_domain(const DomainSource& source, bool allow_invalid) {
  if (source.path.empty()) {
    CODT_VERIFY(!source.expression.empty(), "no input: give a surface file, a 2D boundary file, or --implicit EXPR --box ...");
    return std::make_unique<ImplicitDomain>(source.expression, source.box, source.grid_cells);
  }
  CODT_VERIFY(source.expression.empty(), "give either an input file or --implicit, not both");
  CODT_VERIFY(std::filesystem::exists(source.path), source.path << ": no such file");
  std::string ext = std::filesystem::path(source.path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".xy") return std::make_unique<PolygonDomain>(source.path);
  CODT_VERIFY(ext == ".stl" || ext == ".off" || ext == ".obj" || ext == ".ply",
              source.path << ": unknown extension '" << ext << "' (expected .stl, .off, .obj, .ply, or .xy for a 2D boundary)");
  return std::make_unique<SurfaceDomain>(source.path, allow_invalid);
}

}  // namespace codt::domain
