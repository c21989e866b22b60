// codt: curved (Bézier) triangle and tetrahedron meshes by Curved Optimal Delaunay Triangulation
// (Feng, Alliez, Busé, Delingette, Desbrun, ACM TOG 2018). Thin front end: parsing, logging, exit codes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>

#include "codt/version.hpp"
#include "core/verify.hpp"
#include "domain/domain_check.hpp"
#include "io/mesh_writers.hpp"
#include "io/msh_reader.hpp"
#include "io/schedule.hpp"
#include "optimize/adaptation.hpp"
#include "optimize/mesher.hpp"
#include "report/report.hpp"
#include "sizing/sizing_factory.hpp"

namespace {

// Exit codes: 0 success; 1 command-line usage (CLI11); 2 bad input; 3 internal error; 4 the mesh has an
// element whose Jacobian is not positive (the mesh is still written, flagged in the report); 130 interrupted.
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;
constexpr int kExitInvalidMesh = 4;
constexpr int kExitInterrupted = 130;

// The built-in domain of `codt mesh` without input: the unit sphere.
const char* kDefaultExpression = "x^2+y^2+z^2-1";
const std::vector<double> kDefaultBox = {-1.2, -1.2, -1.2, 1.2, 1.2, 1.2};

std::atomic<bool> interrupted{false};

// One line on stderr.
void fail(const std::string& message) { std::cerr << "codt: error: " << message << std::endl; }

extern "C" void on_signal(int) {
  if (interrupted.exchange(true)) std::_Exit(kExitInterrupted);  // a second signal: stop now (nothing is written yet)
}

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
  fail(summary["input"].get<std::string>() + ": " + problem);
  return kExitBadInput;
}

struct ReportOptions {
  std::string mesh;
  bool json = false;
  unsigned seed = 1;
  double sharp_angle_deg = 60.0;
};

// Human-readable lines of the report fields that describe a mesh.
void print_figures(const nlohmann::json& r) {
  const bool two_d = r["dimension"] == 2;
  const nlohmann::json& j = r["jacobian"];
  const nlohmann::json& q = r["quality"];
  std::printf("mesh                %d%s, order %d: %d vertices, %d elements, %d boundary faces\n", r["dimension"].get<int>(), "D",
              r["order"].get<int>(), r["vertices"].get<int>(), r["elements"].get<int>(), r["boundary_faces"].get<int>());
  std::printf("validity            %d certified valid, %d invalid, %d uncertain%s\n", j["certified_elements"].get<int>(),
              j["invalid_elements"].get<int>(), j["uncertain_elements"].get<int>(), j["certified_valid"].get<bool>() ? " (all certified)" : "");
  std::printf("scaled Jacobian     min %.4f\n", j["min_scaled"].get<double>());
  std::printf("proxy %s %.2f to %.2f deg, %d elements under 20 deg\n", two_d ? "angles      " : "dihedrals   ",
              q[two_d ? "min_angle_deg" : "min_dihedral_deg"].get<double>(), q[two_d ? "max_angle_deg" : "max_dihedral_deg"].get<double>(),
              q["elements_below_20_deg"].get<int>());
  if (r.contains("hausdorff"))
    std::printf("Hausdorff           %.4f%% of the diagonal (mesh to domain %.4f%%, domain to mesh %.4f%%, mean %.4f%%)\n",
                r["hausdorff"]["two_sided_pct"].get<double>(), r["hausdorff"]["mesh_to_domain_pct"].get<double>(),
                r["hausdorff"]["domain_to_mesh_pct"].get<double>(), r["hausdorff"]["mean_pct"].get<double>());
  if (r.contains("features") && r["features"]["creases"].get<int>() > 0) {
    const nlohmann::json& f = r["features"];
    std::printf("features            %d creases, %d corners at %.0f deg; %d mesh crease edges, crease Hausdorff %s%% of the diagonal\n",
                f["creases"].get<int>(), f["corners"].get<int>(), f["sharp_angle_deg"].get<double>(), f["mesh_crease_edges"].get<int>(),
                f["crease_hausdorff_pct"].is_null() ? "(no mesh crease)" : std::to_string(f["crease_hausdorff_pct"].get<double>()).c_str());
  }
  for (const nlohmann::json& w : j["worst_elements"]) {
    const std::vector<double> c = w["centroid"];
    std::printf("worst element       %-7d scaled Jacobian %8.4f  %-16s at (%s)\n", w["id"].get<int>(), w["scaled_jacobian"].get<double>(),
                w["certificate"].get<std::string>().c_str(),
                (std::to_string(c[0]) + ", " + std::to_string(c[1]) + (c.size() > 2 ? ", " + std::to_string(c[2]) : "")).c_str());
  }
}

int run_report(const InputOptions& domain_input, const ReportOptions& options) {
  const codt::mesh::BezierMesh mesh = codt::io::read_msh(options.mesh);
  std::unique_ptr<codt::domain::Domain> domain;
  if (!domain_input.path.empty() || !domain_input.implicit.empty()) {
    domain = codt::domain::open_domain(source_of(domain_input));
    CODT_VERIFY(domain->dimension() == mesh.dim, options.mesh << " is a " << mesh.dim << "D mesh but the domain is " << domain->dimension() << "D");
  }
  const codt::report::Figures figures = codt::report::mesh_figures(mesh, codt::mesh::mesh_boundary(mesh), domain.get(), options.seed, 1, options.sharp_angle_deg);
  nlohmann::json report = figures.report;
  report["input"] = options.mesh;
  if (domain) report["domain"] = domain->description();
  if (options.json) std::cout << report.dump(2) << "\n";
  else print_figures(report);
  if (figures.invalid_elements > 0) {
    fail(options.mesh + ": " + std::to_string(figures.invalid_elements) + " elements have a non-positive Jacobian");
    return kExitInvalidMesh;
  }
  return 0;
}

struct MeshOptions {
  std::string schedule_path, msh, vtu, report, svg;
  bool vtu_lagrange = false;
  std::vector<std::string> overrides;
  int vertices = 0, order = 0, threads = -1;
  long long seed = -1;
  std::string backend;
  bool quiet = false, verbose = false;
};

// Stages for --order N: orders from 1, up by at most 2 per stage (1; 1,2; 1,3; 1,3,4; 1,3,5). The first
// keeps the settings of the schedule's first stage; the curved ones take those of the schedule's last
// curved stage, or else the first stage's with λ held at its final value instead of ramped again, so the
// boundary fit reached at order 1 is kept.
nlohmann::json stages_for_order(int order, const nlohmann::json& resolved_stages) {
  const nlohmann::json& first = resolved_stages.front();
  nlohmann::json curved = first;
  curved["lambda_start"] = first["lambda_end"];
  curved["ramp_rounds"] = 1;
  for (const nlohmann::json& stage : resolved_stages)
    if (stage["order"].get<int>() > 1) curved = stage;
  nlohmann::json stages = nlohmann::json::array({first});
  stages[0]["order"] = 1;
  for (int o = 1; o < order;) {
    nlohmann::json stage = curved;
    stage["order"] = o = std::min(order, o + 2);
    stages.push_back(stage);
  }
  return stages;
}

nlohmann::json resolved_schedule(const MeshOptions& o) {
  nlohmann::json user = o.schedule_path.empty() ? nlohmann::json::object() : codt::io::load_schedule_file(o.schedule_path);
  if (o.order > 0) user["stages"] = stages_for_order(o.order, codt::io::resolve_schedule(user)["stages"]);
  for (const std::string& assignment : o.overrides) codt::io::apply_override(user, assignment);
  if (o.vertices > 0) user["vertices"] = o.vertices;
  if (o.threads >= 0) user["threads"] = o.threads;
  if (o.seed >= 0) user["seed"] = o.seed;
  if (!o.backend.empty()) user["backend"] = o.backend;
  for (const auto& [key, value] : {std::pair{"msh", o.msh}, {"vtu", o.vtu}, {"report", o.report}, {"svg", o.svg}})
    if (!value.empty()) user["outputs"][key] = value;
  if (o.vtu_lagrange) user["outputs"]["vtu_cells"] = "lagrange";
  return codt::io::resolve_schedule(user);
}

void print_round(const codt::optimize::RoundRecord& r) {
  if (r.round == 0)
    spdlog::info("{:>5} {:>5} {:>5} {:>9} {:>13} {:>9} {:>4} {:>7} {:>8} {:>8} {:>8}", "stage", "order", "round", "lambda", "energy",
                 "max_move", "topo", "verts", "elems", "gap/h", "elapsed");
  spdlog::info("{:>5} {:>5} {:>5} {:>9.3g} {:>13.6e} {:>9.2e} {:>4} {:>7} {:>8} {:>8.2e} {:>7.2f}s", r.stage, r.order, r.round, r.lambda, r.energy,
               r.max_move, r.topology_changes, r.vertices, r.elements, r.mean_gap, r.elapsed);
}

// What the mesh did not keep, on stdout as warnings (-q prints them too): a boundary whose topology is
// not the domain's (a part thinner than the elements, or a hole narrower, is not in the mesh), a
// boundary that is not a manifold, and a vertex count more than 10 % from the budget, with the vertices
// compaction dropped.
void warn_of_losses(const nlohmann::json& report, int budget) {
  if (report.contains("topology_matches") && !report["topology_matches"].get<bool>()) {
    const nlohmann::json &mesh = report["boundary_topology"], &domain = report["domain_topology"];
    spdlog::warn("warning: the mesh boundary's topology ({} components, Euler characteristic {}) is not the domain's ({}, {}): a part "
                 "thinner than the elements, or a hole narrower, is not in the mesh (more --vertices, or --set sizing.kind='\"lfs\"', may keep it)",
                 mesh["components"].get<int>(), mesh["euler_characteristic"].get<int>(), domain["components"].get<int>(),
                 domain["euler_characteristic"].get<int>());
  }
  const nlohmann::json& boundary = report["boundary_topology"];
  const int pinched_edges = boundary["non_manifold_edges"].get<int>(), pinched_vertices = boundary["non_manifold_vertices"].get<int>();
  if (pinched_edges + pinched_vertices > 0)
    spdlog::warn("warning: the mesh boundary is not a manifold: {} edges on other than two boundary faces, {} vertices where parts touch",
                 pinched_edges, pinched_vertices);
  const int vertices = report["vertices"].get<int>(), dropped = report["compaction"]["dropped_vertices"].get<int>();
  if (std::abs(vertices - budget) > 0.1 * budget)
    spdlog::warn("warning: {} vertices, {:.0f} % {} the budget of {}{}", vertices, 100.0 * std::abs(vertices - budget) / budget,
                 vertices < budget ? "under" : "over", budget,
                 dropped > 0 ? fmt::format(" ({} dropped where no element inside the domain held them)", dropped) : "");
}

int run_mesh(const InputOptions& input, const MeshOptions& options) {
  if (options.quiet) spdlog::set_level(spdlog::level::warn);
  if (options.verbose) spdlog::set_level(spdlog::level::debug);
  const nlohmann::json schedule_json = resolved_schedule(options);
  const codt::io::Schedule schedule = codt::io::schedule_from_json(schedule_json);
  codt::domain::DomainSource source = source_of(input);
  if (source.path.empty() && source.expression.empty()) source = {"", kDefaultExpression, kDefaultBox, 0};
  const std::unique_ptr<codt::domain::Domain> domain = codt::domain::open_domain(source);
  spdlog::info("domain: {} ({}D), {} vertices wanted", domain->description(), domain->dimension(), schedule.vertices);
  const std::unique_ptr<codt::sizing::SizingField> shape = codt::sizing::make_sizing_shape(schedule, *domain);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const codt::optimize::AdaptedRun adapted = codt::optimize::run_adapted_mesher(*domain, shape.get(), schedule, print_round, &interrupted);
  const codt::optimize::MeshResult& result = adapted.result;
  if (interrupted) {
    fail("interrupted after " + std::to_string(result.rounds.size()) + " rounds: nothing written");
    return kExitInterrupted;
  }
  codt::report::RunContext context{domain->description(), schedule_json, result.threads, schedule.seed, "openmp"};
  const codt::report::Outcome outcome = codt::report::assess(*domain, result, adapted.shape, context);
  nlohmann::json report = outcome.report;
  if (adapted.runs.size() > 1) {
    const double diagonal = domain->bounding_box().diagonal();
    std::string runs_text;
    nlohmann::json runs = nlohmann::json::array();
    for (size_t k = 0; k < adapted.runs.size(); ++k) {
      const codt::optimize::AdaptationRun& run = adapted.runs[k];
      const std::string sizing = run.graded         ? " (graded from the boundary)"
                                 : run.feature_size ? " (local feature size)"
                                 : run.refined_faces ? fmt::format(" (finer around {} boundary faces)", run.refined_faces)
                                                     : "";
      const std::string fitting = run.feature_fitting && !schedule.feature_fitting ? " (feature fitting)" : "";
      const std::string softer = run.lambda_cap > 0 ? fmt::format(" (lambda at most {:g})", run.lambda_cap) : "";
      const std::string mended = run.mended && !schedule.mend_manifold ? " (mended)" : "";
      runs_text += fmt::format("{}run {}{}{}{}{} {:.3f} % ({:.1f} deg)", k ? ", " : "", k + 1, sizing, softer, mended, fitting,
                               100 * run.hausdorff / diagonal, run.min_dihedral_deg);
      runs.push_back({{"refined_faces", run.refined_faces},
                      {"graded", run.graded},
                      {"feature_size", run.feature_size},
                      {"feature_fitting", run.feature_fitting},
                      {"lambda_cap", run.lambda_cap},
                      {"dropped_vertices", run.dropped_vertices},
                      {"mended", run.mended},
                      {"keeps_topology", run.keeps_topology},
                      {"vertices", run.vertices},
                      {"two_sided_pct", 100 * run.hausdorff / diagonal},
                      {"reported_pct", 100 * run.reported / diagonal},
                      {"min_dihedral_deg", run.min_dihedral_deg},
                      {"not_certified_elements", run.not_certified}});
    }
    const std::string written =
        adapted.written == adapted.kept ? "" : fmt::format(", run {} written (closer by the report's measure)", adapted.written + 1);
    spdlog::info("adaptation: {}: run {} kept{}", runs_text, adapted.kept + 1, written);
    report["adaptation"] = {{"runs", runs}, {"followed_run", adapted.kept + 1}, {"kept_run", adapted.written + 1}};
    report["timings"]["adaptation_s"] = adapted.extra_s;
    report["timings"]["total_s"] = report["timings"]["total_s"].get<double>() + adapted.extra_s;
  }
  // Every output is produced in memory, then each is renamed into place.
  const bool two_d = domain->dimension() == 2;
  std::vector<std::pair<std::string, std::string>> files;
  if (!schedule.msh.empty()) files.emplace_back(schedule.msh, codt::io::msh_text(outcome.mesh));
  if (!schedule.vtu.empty()) files.emplace_back(schedule.vtu, codt::io::vtu_text(outcome.mesh, schedule.vtu_lagrange));
  if (!schedule.svg.empty() && two_d) files.emplace_back(schedule.svg, codt::io::svg_text(outcome.mesh));
  if (!schedule.report.empty()) files.emplace_back(schedule.report, report.dump(2) + "\n");
  for (const auto& [path, text] : files) {
    if (interrupted) {
      fail("interrupted while writing: " + path + " and the files after it were not written");
      return kExitInterrupted;
    }
    codt::io::write_atomically(path, text);
  }
  spdlog::info("{} vertices, {} elements, {} rounds ({}), two-sided Hausdorff {:.3f}% of the diagonal, {} {:.2f} to {:.2f} deg",
               report["vertices"].get<int>(), report["elements"].get<int>(), report["rounds"].get<int>(), report["termination"].get<std::string>(),
               report["hausdorff"]["two_sided_pct"].get<double>(), two_d ? "angles" : "dihedral angles",
               report["quality"][two_d ? "min_angle_deg" : "min_dihedral_deg"].get<double>(),
               report["quality"][two_d ? "max_angle_deg" : "max_dihedral_deg"].get<double>());
  warn_of_losses(report, schedule.vertices);
  if (outcome.invalid_elements > 0) {
    fail(std::to_string(outcome.invalid_elements) + " elements have a non-positive Jacobian (written, and flagged in the report)");
    return kExitInvalidMesh;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Progress and results on stdout; problems on stderr, one line each.
  spdlog::set_default_logger(spdlog::stdout_color_st("codt"));
  spdlog::set_pattern("codt: %v");
  spdlog::set_level(spdlog::level::info);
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
  MeshOptions mesh_options;
  CLI::App* mesh = app.add_subcommand("mesh", "Mesh a domain (default: the built-in unit sphere) and write MSH, VTU, report (and SVG in 2D)");
  add_input_options(*mesh, input, false);
  mesh->add_option("-s,--schedule", mesh_options.schedule_path, "Schedule (JSON); see codt schedule --describe");
  mesh->add_option("-o,--output", mesh_options.msh, "Gmsh MSH 4.1 output (default out.msh)");
  mesh->add_option("--vtu", mesh_options.vtu, "VTK .vtu output (default out.vtu)");
  mesh->add_flag("--vtu-lagrange", mesh_options.vtu_lagrange, "Curved .vtu cells as Lagrange cells (VTK 69/71) instead of Bezier (76/78)");
  mesh->add_option("--report", mesh_options.report, "JSON report (default out.json)");
  mesh->add_option("--svg", mesh_options.svg, "SVG picture of a 2D mesh (default out.svg)");
  mesh->add_option("--set", mesh_options.overrides, "Override a schedule key: --set key.path=value (JSON value)");
  mesh->add_option("--vertices", mesh_options.vertices, "Target number of vertices");
  mesh->add_option("--order", mesh_options.order, "Final Bezier order (stages 1 -> N, at most +2 per stage)");
  mesh->add_option("--threads", mesh_options.threads, "Worker threads (0: all cores)");
  mesh->add_option("--seed", mesh_options.seed, "Seed of every random choice");
  mesh->add_option("--backend", mesh_options.backend, "Energy backend: openmp");
  mesh->add_flag("-q,--quiet", mesh_options.quiet, "Print warnings and errors only");
  mesh->add_flag("-v,--verbose", mesh_options.verbose, "Print debugging detail");
  InputOptions report_domain;
  ReportOptions report_options;
  CLI::App* report = app.add_subcommand("report", "Certify and measure any Gmsh MSH 4.1 / 2.2 triangle or tetrahedron mesh of order 1-5");
  report->add_option("MESH", report_options.mesh, "The mesh (.msh, ASCII)")->required();
  auto* report_path = report->add_option("--domain", report_domain.path, "The domain (surface or .xy file): adds the two-sided Hausdorff distance");
  auto* report_implicit = report->add_option("--implicit", report_domain.implicit, "An implicit domain instead: inside where EXPR < 0");
  report->add_option("--box", report_domain.box, "Box of the implicit domain")->delimiter(',')->needs(report_implicit);
  report_implicit->excludes(report_path);
  report->add_flag("--json", report_options.json, "Print the report object (DESIGN.md) as JSON");
  report->add_option("--seed", report_options.seed, "Seed of an implicit domain's random boundary samples (a surface or loops are sampled at every facet, whatever the seed)")->capture_default_str();
  report->add_option("--sharp-angle", report_options.sharp_angle_deg, "Crease threshold in degrees for the features figures")
      ->capture_default_str();
  bool describe = false;
  CLI::App* schedule = app.add_subcommand("schedule", "About schedules");
  schedule->add_flag("--describe", describe, "Print every schedule key with its type, default and meaning")->required();
  try {
    app.parse(argc, argv);
    if (check->parsed()) return run_check(input, check_options, json);
    if (mesh->parsed()) return run_mesh(input, mesh_options);
    if (report->parsed()) return run_report(report_domain, report_options);
    if (schedule->parsed()) {
      std::cout << codt::io::describe_schedule();
      return 0;
    }
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const codt::Error& e) {
    fail(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fail(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}
