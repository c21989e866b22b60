// The schedule: schema-driven validation, defaults, overrides, and the lambda ramp.
#include <gtest/gtest.h>

#include <regex>

#include "core/verify.hpp"
#include "io/schedule.hpp"

namespace codt::io {
namespace {

using json = nlohmann::json;

std::string error_of(const json& user) {
  try {
    resolve_schedule(user);
  } catch (const codt::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Schedule, DefaultsComeFromTheSchema) {
  const json r = resolve_schedule(json::object());
  EXPECT_EQ(r["vertices"], 1000);
  ASSERT_EQ(r["stages"].size(), 2u);  // orders 1 then 3, as the paper's results (issue 5)
  EXPECT_EQ(r["stages"][0]["order"], 1);
  EXPECT_EQ(r["stages"][0]["lambda_end"], 1000.0);
  EXPECT_EQ(r["stages"][1]["order"], 3);
  EXPECT_EQ(r["stages"][1]["lambda_start"], 1000.0);  // the curved stage holds λ where order 1 left it
  EXPECT_EQ(r["stages"][1]["iterations_per_round"], 10);
  EXPECT_EQ(r["stages"][0]["iterations_per_round"], 10);
  EXPECT_EQ(r["optimizer"]["lbfgs_history"], 5);
  const Schedule s = schedule_from_json(r);
  EXPECT_EQ(s.stages[0].late_iterations_per_round, 30);
  EXPECT_EQ(s.msh, "out.msh");
}

TEST(Schedule, UnknownKeysWrongTypesAndRangesAreErrorsNamingTheKey) {
  EXPECT_EQ(error_of({{"vertice", 10}}), "unknown schedule key 'vertice' (did you mean 'vertices'?)");
  EXPECT_EQ(error_of({{"stages", {{{"order", 1}, {"lamda_end", 5}}}}}), "unknown schedule key 'stages.0.lamda_end' (did you mean 'lambda_end'?)");
  EXPECT_EQ(error_of({{"vertices", "many"}}), "schedule key 'vertices': expected an integer, got \"many\"");
  EXPECT_EQ(error_of({{"vertices", 2}}), "schedule key 'vertices': 2 is below the minimum 8");
  EXPECT_EQ(error_of({{"sizing", {{"kind", "fancy"}}}}), "schedule key 'sizing.kind': \"fancy\" is not one of [\"uniform\",\"lfs\",\"graded\",\"radial\",\"expression\"]");
  EXPECT_EQ(error_of({{"stages", json::array()}}), "schedule key 'stages': needs at least one element");
  EXPECT_NE(error_of({{"stages", {{{"order", 1}}, {{"order", 4}}}}}).find("at most 2 per stage"), std::string::npos);
}

TEST(Schedule, OverridesByDottedPathParseJsonValues) {
  json user = json::object();
  apply_override(user, "vertices=2000");
  apply_override(user, "sizing.kind=lfs");
  apply_override(user, "stages.0.lambda_end=10");
  apply_override(user, "stages.1.order=3");
  const json r = resolve_schedule(user);
  EXPECT_EQ(r["vertices"], 2000);
  EXPECT_EQ(r["sizing"]["kind"], "lfs");
  EXPECT_EQ(r["stages"][0]["lambda_end"], 10.0);
  EXPECT_EQ(r["stages"][1]["order"], 3);
  EXPECT_THROW(apply_override(user, "novalue"), codt::Error);
  EXPECT_THROW(apply_override(user, "stages.x.order=1"), codt::Error);
}

TEST(Schedule, DescribeListsEveryKeyWithTypeDefaultAndDoc) {
  const std::string text = describe_schedule();
  for (const char* key : {"vertices", "sizing.kind", "stages", "stages.N.lambda_end", "optimizer.lbfgs_history", "outputs.msh"})
    EXPECT_NE(text.find(std::string(key) + "\n"), std::string::npos) << key;
  EXPECT_NE(text.find("integer [1, 100], default 5"), std::string::npos);
}

TEST(Schedule, LambdaRampsGeometricallyFromStartToEnd) {
  StageSettings stage;
  EXPECT_DOUBLE_EQ(stage.lambda_at(0), 1.0);
  EXPECT_NEAR(stage.lambda_at(10), std::sqrt(1000.0), 1e-9);
  EXPECT_DOUBLE_EQ(stage.lambda_at(20), 1000.0);
  EXPECT_DOUBLE_EQ(stage.lambda_at(50), 1000.0);
  stage.geometric_ramp = false;
  EXPECT_DOUBLE_EQ(stage.lambda_at(10), 500.5);
}

}  // namespace
}  // namespace codt::io
