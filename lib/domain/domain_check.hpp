#pragma once
// `codt check`: what a domain is, in figures a user can act on.
#include <nlohmann/json.hpp>
#include <string>

#include "domain/open_domain.hpp"

namespace codt::domain {

struct CheckOptions {
  double sharp_angle_deg = 60.0;  ///< crease threshold: angle between the normals of two faces
  int lfs_samples = 500;          ///< least number of boundary samples for the lfs estimate
  unsigned seed = 1;
};

/// The summary of a domain as one JSON object: input, kind, dimension, box, diagonal, volume,
/// boundary_measure, components, closed/manifold/self-intersection counts (surfaces), sharp edges and
/// corners, lfs range, seconds. `problem` holds the first problem of an invalid surface (then volume
/// and lfs are absent) and is empty otherwise.
nlohmann::json check_domain(const DomainSource& source, const CheckOptions& options);

/// The same summary as aligned text lines.
std::string format_check(const nlohmann::json& summary);

}  // namespace codt::domain
