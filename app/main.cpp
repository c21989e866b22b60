// codt: curved (Bézier) triangle and tetrahedron meshes by Curved Optimal Delaunay Triangulation
// (Feng, Alliez, Busé, Delingette, Desbrun, ACM TOG 2018). Thin front end: parsing, logging, exit codes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <spdlog/spdlog.h>

#include "codt/version.hpp"
#include "core/verify.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

std::string version_line() { return std::string("codt ") + codt::kVersion; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"codt " + std::string(codt::kVersion) +
               ": curved Bezier triangle and tetrahedron meshes by Curved Optimal Delaunay Triangulation "
               "(Feng et al., ACM TOG 2018)"};
  app.set_version_flag("--version", version_line(), "Print the version and exit");
  app.footer("Subcommands (mesh, check, report, schedule) are listed above once available.");
  try {
    app.parse(argc, argv);
    if (argc == 1) std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const codt::Error& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return kExitInternal;
  }
}
