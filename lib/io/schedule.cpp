#include "io/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "codt/schedule_schema.hpp"
#include "core/verify.hpp"

namespace codt::io {
namespace {

using json = nlohmann::json;

bool is_leaf(const json& node) { return node.is_object() && node.contains("type") && node["type"].is_string() && node.contains("doc"); }

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string suggestion(const json& group, const std::string& key) {
  std::string best;
  size_t best_distance = 3;  // suggest only near misses
  for (const auto& [name, _] : group.items())
    if (const size_t d = edit_distance(key, name); d < best_distance) best = name, best_distance = d;
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

json resolve_group(const json& group, const json& user, const std::string& path);

json resolve_leaf(const json& leaf, const json& value, const std::string& path) {
  const std::string type = leaf["type"];
  const std::string where = "schedule key '" + path + "'";
  if (type == "integer") {
    const bool integral = value.is_number_integer() || (value.is_number_float() && std::isfinite(value.get<double>()) &&
                                                         value.get<double>() == std::floor(value.get<double>()));
    CODT_VERIFY(integral, where << ": expected an integer, got " << value.dump());
  } else if (type == "number") {
    CODT_VERIFY(value.is_number() && std::isfinite(value.get<double>()), where << ": expected a number, got " << value.dump());
  } else if (type == "string") {
    CODT_VERIFY(value.is_string(), where << ": expected a string, got " << value.dump());
    if (leaf.contains("enum")) {
      const auto& choices = leaf["enum"];
      CODT_VERIFY(std::find(choices.begin(), choices.end(), value) != choices.end(),
                  where << ": " << value.dump() << " is not one of " << choices.dump());
    }
  } else if (type == "boolean") {
    CODT_VERIFY(value.is_boolean(), where << ": expected true or false, got " << value.dump());
  } else if (type == "array") {
    CODT_VERIFY(value.is_array(), where << ": expected an array, got " << value.dump());
    if (leaf.contains("items")) {
      CODT_VERIFY(!value.empty(), where << ": needs at least one element");
      json out = json::array();
      for (size_t k = 0; k < value.size(); ++k) out.push_back(resolve_group(leaf["items"], value[k], path + "." + std::to_string(k)));
      return out;
    }
    for (const json& v : value) CODT_VERIFY(v.is_number(), where << ": expected numbers, got " << v.dump());
  }
  if (value.is_number()) {
    const double v = value.get<double>();
    if (leaf.contains("min")) CODT_VERIFY(v >= leaf["min"].get<double>(), where << ": " << v << " is below the minimum " << leaf["min"].dump());
    if (leaf.contains("max")) CODT_VERIFY(v <= leaf["max"].get<double>(), where << ": " << v << " is above the maximum " << leaf["max"].dump());
  }
  return type == "integer" ? json(value.get<long long>()) : value;
}

json resolve_group(const json& group, const json& user, const std::string& path) {
  CODT_VERIFY(user.is_object(), "schedule key '" << (path.empty() ? "(top)" : path) << "': expected an object, got " << user.dump());
  for (const auto& [key, _] : user.items())
    CODT_VERIFY(group.contains(key), "unknown schedule key '" << join(path, key) << "'" << suggestion(group, key));
  json out = json::object();
  for (const auto& [key, node] : group.items()) {
    const std::string here = join(path, key);
    if (is_leaf(node)) out[key] = resolve_leaf(node, user.contains(key) ? user[key] : node["default"], here);
    else out[key] = resolve_group(node, user.contains(key) ? user[key] : json::object(), here);
  }
  return out;
}

void describe(const json& group, const std::string& path, std::ostringstream& out) {
  for (const auto& [key, node] : group.items()) {
    const std::string here = join(path, key);
    if (!is_leaf(node)) {
      describe(node, here, out);
      continue;
    }
    std::string type = node["type"];
    if (node.contains("enum")) type += " " + node["enum"].dump();
    if (node.contains("min") || node.contains("max"))
      type += " [" + (node.contains("min") ? node["min"].dump() : "") + ", " + (node.contains("max") ? node["max"].dump() : "") + "]";
    out << here << "\n    " << type << ", default " << node["default"].dump() << "\n    " << node["doc"].get<std::string>() << "\n";
    if (node.contains("items")) describe(node["items"], here + ".N", out);
  }
}

}  // namespace

const nlohmann::json& schedule_schema() {
  static const json schema = json::parse(kScheduleSchema);
  return schema;
}

nlohmann::json load_schedule_file(const std::string& path) {
  std::ifstream in(path);
  CODT_VERIFY(in, path << ": cannot open the schedule");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    std::string message = e.what();
    if (const size_t at = message.find("parse error"); at != std::string::npos) message = message.substr(at);
    CODT_VERIFY(false, path << ": not valid JSON: " << message);
  }
  return {};
}

void apply_override(nlohmann::json& schedule, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  CODT_VERIFY(eq != std::string::npos && eq > 0, "--set " << assignment << ": expected key=value (e.g. --set vertices=2000)");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error&) {
    value = text;  // a bare word: a string
  }
  if (!schedule.is_object()) schedule = json::object();
  json* node = &schedule;
  json schema_node = schedule_schema();
  std::istringstream parts(key);
  std::string part, done;
  std::vector<std::string> names;
  while (std::getline(parts, part, '.')) names.push_back(part);
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    const bool last = k + 1 == names.size();
    if (node->is_array()) {
      CODT_VERIFY(!name.empty() && std::all_of(name.begin(), name.end(), ::isdigit),
                  "--set " << key << ": '" << done << "' is a list: address its elements by index");
      const size_t index = std::stoul(name);
      CODT_VERIFY(index <= node->size(), "--set " << key << ": '" << done << "' has " << node->size() << " elements");
      if (index == node->size()) node->push_back(json::object());
      node = &(*node)[index];
    } else {
      if (!node->is_object()) *node = json::object();
      if (!node->contains(name) && !last) {
        // An array key not given yet starts from its default (e.g. the default stages).
        const json* s = schema_node.contains(name) ? &schema_node[name] : nullptr;
        (*node)[name] = s && is_leaf(*s) ? (*s)["default"] : json::object();
      }
      node = &(*node)[name];
      if (schema_node.is_object() && schema_node.contains(name)) {
        json next = schema_node[name];
        schema_node = is_leaf(next) && next.contains("items") ? next["items"] : next;
      }
    }
    if (last) *node = value;
    done = done.empty() ? name : done + "." + name;
  }
}

nlohmann::json resolve_schedule(const nlohmann::json& user) {
  json resolved = resolve_group(schedule_schema(), user.is_null() ? json::object() : user, "");
  const json& stages = resolved["stages"];
  for (size_t k = 0; k < stages.size(); ++k) {
    const int order = stages[k]["order"];
    const int previous = k == 0 ? 1 : stages[k - 1]["order"].get<int>();
    CODT_VERIFY(order - previous <= 2 && order >= previous,
                "schedule key 'stages." << k << ".order': from order " << previous << " to " << order
                                        << ": the order may rise by at most 2 per stage and never fall");
  }
  return resolved;
}

std::string describe_schedule() {
  std::ostringstream out;
  describe(schedule_schema(), "", out);
  return out.str();
}

double StageSettings::lambda_at(int round) const {
  const double t = std::min(1.0, static_cast<double>(round) / std::max(1, ramp_rounds));
  if (!geometric_ramp || lambda_start <= 0 || lambda_end <= 0) return lambda_start + t * (lambda_end - lambda_start);
  return lambda_start * std::pow(lambda_end / lambda_start, t);
}

Schedule schedule_from_json(const nlohmann::json& r) {
  Schedule s;
  s.vertices = r["vertices"];
  s.seed = r["seed"].get<unsigned>();
  s.threads = r["threads"];
  const json& z = r["sizing"];
  s.sizing_kind = z["kind"];
  s.kappa = z["kappa"];
  s.lipschitz = z["lipschitz"];
  s.radial_center = z["center"].get<std::vector<double>>();
  s.radial_slope = z["slope"];
  s.sizing_expression = z["expression"];
  s.lfs_samples = z["lfs_samples"];
  for (const json& st : r["stages"]) {
    StageSettings stage;
    stage.order = st["order"];
    stage.lambda_start = st["lambda_start"];
    stage.lambda_end = st["lambda_end"];
    stage.geometric_ramp = st["ramp"] == "geometric";
    stage.ramp_rounds = st["ramp_rounds"];
    stage.max_rounds = st["max_rounds"];
    stage.iterations_per_round = st["iterations_per_round"];
    stage.late_iterations_per_round = st["late_iterations_per_round"];
    stage.move_tolerance = st["move_tolerance"];
    stage.energy_tolerance = st["energy_tolerance"];
    s.stages.push_back(stage);
  }
  s.extra_degree = r["cubature"]["extra_degree"];
  s.boundary_degree = r["cubature"]["boundary_degree"];
  s.lbfgs_history = r["optimizer"]["lbfgs_history"];
  s.max_move = r["optimizer"]["max_move"];
  s.perturb_below_deg = r["optimizer"]["perturb_below_deg"];
  s.interpolate_boundary = r["boundary"]["interpolate"];
  s.boundary_fit_steps = r["boundary"]["fit_steps"];
  s.interior_relaxation = r["boundary"]["interior_relaxation"];
  s.raise_jacobian_below = r["boundary"]["raise_jacobian_below"];
  s.adapt_sizing = r["boundary"]["adapt"];
  s.adapt_runs = r["boundary"]["adapt_runs"];
  s.insertion_rounds = r["boundary"]["insertion_rounds"];
  s.peel_slivers = r["boundary"]["peel_slivers"];
  s.mend_manifold = r["boundary"]["mend_manifold"];
  s.rescue_ratio = r["boundary"]["rescue_ratio"];
  s.sharp_angle_deg = r["boundary"]["sharp_angle_deg"];
  s.feature_fitting = r["boundary"]["feature_fitting"];
  s.return_to_features = r["boundary"]["return_to_features"];
  s.adapt_features = r["boundary"]["adapt_features"];
  s.adapt_mend = r["boundary"]["adapt_mend"];
  s.adapt_soft_lambda = r["boundary"]["adapt_soft_lambda"];
  s.domain_samples_per_face = r["boundary"]["domain_samples_per_face"];
  s.msh = r["outputs"]["msh"];
  s.vtu = r["outputs"]["vtu"];
  s.vtu_lagrange = r["outputs"]["vtu_cells"] == "lagrange";
  s.report = r["outputs"]["report"];
  s.svg = r["outputs"]["svg"];
  return s;
}

}  // namespace codt::io
