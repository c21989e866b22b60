#pragma once
// The schedule: every knob of a run, validated against configs/schema.json (embedded at build time),
// which is the one source of the keys, their types, defaults, ranges and documentation.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace codt::io {

/// The schema: a tree whose leaves are {"type", "default", "doc", [min, max, enum, items]}.
const nlohmann::json& schedule_schema();

/// Reads a schedule file (JSON). Throws codt::Error on a missing file or bad JSON (with the line).
nlohmann::json load_schedule_file(const std::string& path);

/// Applies one `--set key.path=value` override; the value is parsed as JSON, and a word that is not
/// JSON is taken as a string (`--set sizing.kind=lfs`). Array elements are addressed by index.
void apply_override(nlohmann::json& schedule, const std::string& assignment);

/// Validates against the schema and fills every default: unknown keys (with a suggestion), wrong
/// types and values out of range are errors naming the key. Returns the full resolved schedule.
nlohmann::json resolve_schedule(const nlohmann::json& user);

/// Every key with its type, default and meaning, one per line (`codt schedule --describe`).
std::string describe_schedule();

struct StageSettings {
  int order = 1;
  double lambda_start = 1.0, lambda_end = 1000.0;
  bool geometric_ramp = true;
  int ramp_rounds = 20, max_rounds = 60;
  int iterations_per_round = 10, late_iterations_per_round = 30;
  double move_tolerance = 0.002, energy_tolerance = 0.001;
  /// λ at round r (0-based) of the stage (Sec. 3.7: 1 → 1000).
  double lambda_at(int round) const;
};

/// The resolved schedule as typed settings: nothing downstream looks options up by name.
struct Schedule {
  int vertices = 1000;
  unsigned seed = 1;
  int threads = 0;
  std::string sizing_kind = "uniform";
  double kappa = 1.0, lipschitz = 0.3, radial_slope = 0.5;
  std::vector<double> radial_center;
  std::string sizing_expression = "1";
  int lfs_samples = 2000;
  std::vector<StageSettings> stages;
  int extra_degree = 0, boundary_degree = 4;
  int lbfgs_history = 5;
  double max_move = 0.2;
  double perturb_below_deg = 25.0;
  bool interpolate_boundary = true;
  int boundary_fit_steps = 3;
  bool adapt_sizing = true;  ///< more runs, each with its sizing finer where the last one's boundary was farthest (optimize/adaptation)
  int adapt_runs = 5;        ///< the most runs in all when adapting
  int insertion_rounds = 3;  ///< rounds of vertices inserted where the curved boundary ends farthest (3D surfaces, curved last stage)
  int interior_relaxation = 50;
  double raise_jacobian_below = 0.3;
  bool peel_slivers = true;
  bool mend_manifold = false;  ///< the restriction mended where its boundary is not a manifold
  double rescue_ratio = 0.3;
  double sharp_angle_deg = 60.0, domain_samples_per_face = 4.0;
  bool feature_fitting = false;  ///< crease and corner forces, features interpolated (Sec. 3.8)
  bool return_to_features = true;  ///< the initial mesh's vertices on protected creases and corners go back onto them at the end
  bool adapt_features = true;    ///< the adaptation ends with a run with feature fitting, kept when closer
  bool adapt_mend = true;        ///< the adaptation tries a mended run where the kept run's boundary is not the domain's manifold
  double adapt_soft_lambda = 30.0;  ///< the λ cap of the adaptation's softer-fitting run, made where compaction dropped many vertices (0: none)
  std::string msh, vtu, report, svg;
  bool vtu_lagrange = false;  ///< outputs.vtu_cells == "lagrange"
};

/// Typed view of a resolved schedule (resolve_schedule's output).
Schedule schedule_from_json(const nlohmann::json& resolved);

}  // namespace codt::io
