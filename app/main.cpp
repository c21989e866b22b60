// codt: curved (Bézier) triangle and tetrahedron meshes by Curved Optimal Delaunay Triangulation
// (Feng, Alliez, Busé, Delingette, Desbrun, ACM TOG 2018). Thin front end: parsing, logging, exit codes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "codt/version.hpp"
#include "core/verify.hpp"
#include "domain/domain_check.hpp"

namespace {

// Exit codes: 0 success; 1 command-line usage (CLI11); 2 bad input; 3 internal error.
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

struct InputOptions {
  std::string path;
  std::string implicit;
  std::vector<double> box;
};

void add_input_options(CLI::App& command, InputOptions& input, bool required) {
  auto* path = command.add_option("INPUT", input.path, "Surface (.stl .off .obj .ply) or 2D boundary (.xy) file");
  auto* implicit = command.add_option("--implicit", input.implicit, "Implicit domain: inside where EXPR < 0 (in x, y[, z])");
  command.add_option("--box", input.box, "Box of an implicit domain: x0,y0,x1,y1 (2D) or x0,y0,z0,x1,y1,z1 (3D)")
      ->delimiter(',')
      ->needs(implicit);
  implicit->excludes(path);
  if (required) command.require_option(1, 3);
}

codt::domain::DomainSource source_of(const InputOptions& input) {
  if (!input.implicit.empty()) CODT_VERIFY(!input.box.empty(), "--implicit needs --box (4 numbers in 2D, 6 in 3D)");
  return {input.path, input.implicit, input.box, 0};
}

int run_check(const InputOptions& input, const codt::domain::CheckOptions& options, bool json) {
  const nlohmann::json summary = codt::domain::check_domain(source_of(input), options);
  if (json) std::cout << summary.dump(2) << "\n";
  else std::cout << codt::domain::format_check(summary);
  const std::string problem = summary["problem"].get<std::string>();
  if (problem.empty()) return 0;
  spdlog::error("{}: {}", summary["input"].get<std::string>(), problem);
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_st("codt"));
  spdlog::set_pattern("codt: %l: %v");
  CLI::App app{"codt " + std::string(codt::kVersion) +
               ": curved Bezier triangle and tetrahedron meshes by Curved Optimal Delaunay Triangulation "
               "(Feng et al., ACM TOG 2018)"};
  app.set_version_flag("--version", std::string("codt ") + codt::kVersion, "Print the version and exit");

  InputOptions input;
  codt::domain::CheckOptions check_options;
  bool json = false;
  CLI::App* check = app.add_subcommand("check", "Describe a domain: box, volume, closed/manifold/self-intersections, "
                                                "sharp features, local feature size");
  add_input_options(*check, input, true);
  check->add_flag("--json", json, "Print the summary as one JSON object");
  check->add_option("--sharp-angle", check_options.sharp_angle_deg, "Crease threshold in degrees (angle between face normals)")
      ->capture_default_str();
  check->add_option("--lfs-samples", check_options.lfs_samples, "Boundary samples for the lfs estimate")->capture_default_str();
  check->add_option("--seed", check_options.seed, "Seed of the boundary sampling")->capture_default_str();
  try {
    app.parse(argc, argv);
    if (check->parsed()) return run_check(input, check_options, json);
    std::fputs(app.help().c_str(), stdout);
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
