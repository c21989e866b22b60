#include "domain/domain_check.hpp"

#include <chrono>
#include <sstream>

#include "domain/implicit_domain.hpp"
#include "domain/polygon_domain.hpp"
#include "domain/surface_domain.hpp"
#include "sizing/lfs.hpp"

namespace codt::domain {

nlohmann::json check_domain(const DomainSource& source, const CheckOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<Domain> domain = open_domain(source, true);
  const int d = domain->dimension();
  nlohmann::json s;
  s["input"] = domain->description();
  s["dimension"] = d;
  const BoundingBox box = domain->bounding_box();
  s["box"] = {{"min", std::vector<double>(box.min.begin(), box.min.begin() + d)},
              {"max", std::vector<double>(box.max.begin(), box.max.begin() + d)}};
  s["diagonal"] = box.diagonal();
  s["problem"] = "";
  if (const auto* surface = dynamic_cast<const SurfaceDomain*>(domain.get())) {
    const SurfaceDiagnosis& g = surface->diagnosis();
    s["kind"] = "surface";
    s["vertices"] = g.vertices;
    s["faces"] = g.faces;
    s["unused_vertices"] = g.unused_vertices;
    s["closed"] = g.boundary_edges == 0;
    s["boundary_edges"] = g.boundary_edges;
    s["manifold"] = g.nonmanifold_edges == 0 && g.nonmanifold_vertices == 0;
    s["nonmanifold_edges"] = g.nonmanifold_edges;
    s["nonmanifold_vertices"] = g.nonmanifold_vertices;
    s["degenerate_faces"] = g.degenerate_faces;
    s["self_intersections"] = g.self_intersections;
    s["problem"] = g.first_problem;
    if (!surface->valid()) {
      s["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return s;
    }
  } else {
    s["kind"] = dynamic_cast<const ImplicitDomain*>(domain.get()) ? "implicit" : "boundary file";
  }
  s["volume"] = domain->volume();
  s["boundary_measure"] = domain->boundary_measure();
  s["components"] = domain->boundary_components();
  const SharpFeatures features = domain->sharp_features(options.sharp_angle_deg);
  s["sharp_angle_deg"] = options.sharp_angle_deg;
  s["sharp_edges"] = features.crease_edges.size();
  s["corners"] = features.corners.size();
  const sizing::FeatureSizeSamples lfs = sizing::estimate_local_feature_size(*domain, options.lfs_samples, options.seed, true);
  s["lfs"] = {{"min", lfs.min()}, {"max", lfs.max()}, {"samples", lfs.lfs.size()}};
  s["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

std::string format_check(const nlohmann::json& s) {
  std::ostringstream out;
  out.precision(6);
  auto row = [&](const std::string& key, const auto& value) { out << key << std::string(20 - key.size(), ' ') << value << "\n"; };
  auto vec = [](const nlohmann::json& v) {
    std::ostringstream t;
    t.precision(6);
    t << "(";
    for (size_t k = 0; k < v.size(); ++k) t << (k ? ", " : "") << v[k].get<double>();
    return t.str() + ")";
  };
  const bool three_d = s["dimension"] == 3;
  row("input", s["input"].get<std::string>());
  row("kind", s["kind"].get<std::string>() + (three_d ? " (3D)" : " (2D)"));
  row("box", vec(s["box"]["min"]) + " - " + vec(s["box"]["max"]));
  row("diagonal", s["diagonal"].get<double>());
  if (s["kind"] == "surface") {
    row("vertices / faces", std::to_string(s["vertices"].get<int>()) + " / " + std::to_string(s["faces"].get<int>()) +
                                (s["unused_vertices"].get<int>() > 0 ? " (" + std::to_string(s["unused_vertices"].get<int>()) + " unused vertices left out)" : ""));
    row("closed", std::string(s["closed"] ? "yes" : "no") + " (" + std::to_string(s["boundary_edges"].get<int>()) + " boundary edges)");
    row("manifold", std::string(s["manifold"] ? "yes" : "no") + " (" + std::to_string(s["nonmanifold_edges"].get<int>()) + " non-manifold edges, " +
                        std::to_string(s["nonmanifold_vertices"].get<int>()) + " non-manifold vertices)");
    row("degenerate faces", s["degenerate_faces"].get<int>());
    row("self-intersections", s["self_intersections"].get<int>());
  }
  if (!s["problem"].get<std::string>().empty()) {
    row("problem", s["problem"].get<std::string>());
    return out.str();
  }
  row(three_d ? "volume" : "area", s["volume"].get<double>());
  row(three_d ? "boundary area" : "boundary length", s["boundary_measure"].get<double>());
  row("components", s["components"].get<int>());
  std::ostringstream sharp;
  sharp << s["sharp_edges"].get<int>() << " sharp edges, " << s["corners"].get<int>() << " corners (at "
        << s["sharp_angle_deg"].get<double>() << " deg)";
  row("sharp features", sharp.str());
  std::ostringstream lfs;
  lfs.precision(6);
  lfs << s["lfs"]["min"].get<double>() << " - " << s["lfs"]["max"].get<double>() << " (" << s["lfs"]["samples"].get<int>()
      << " samples)";
  row("lfs", lfs.str());
  std::ostringstream seconds;
  seconds.precision(3);
  seconds << s["seconds"].get<double>() << " s";
  row("time", seconds.str());
  return out.str();
}

}  // namespace codt::domain
