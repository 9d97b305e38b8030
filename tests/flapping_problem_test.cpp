// The flapping-wing design problem: design-variable paths, objective signs, constraint
// scaling, failed evaluations.
#include "flapir/study/flapping_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "flapir/physics/flapping_mav.hpp"
#include "flapir/io/config_loader.hpp"

namespace flapir::study {
namespace {

// The Fritz & Long gull wing on the inviscid NACA 8306 polar: a design whose lifting line
// converges at every step of the variables' range (a design with a step that does not fails).
Design default_design() {
  return io::load_design(std::string(FLAPIR_SOURCE_DIR) + "/configs/cases/fritz_long_gull.yaml").design;
}

double output(const Design& d, const std::string& name) {
  for (const SummaryOutput& o : summary_outputs(FlappingMAV(d).simulate()))
    if (o.name == name) return o.value;
  ADD_FAILURE() << "no output " << name;
  return 0.0;
}

TEST(DesignPaths, SetTheNamedField) {
  Design d = default_design();
  std::string error;
  ASSERT_TRUE(set_design_value(d, "frequency_hz", 7.5, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "flight.speed", 9.0, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "wings[0].geometry.root_chord", 0.08, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "wings[0].kinematics.flap.amplitude_deg", 25, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "wings[0].kinematics.pitch.mean_deg", 2, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "wings[0].kinematics.sweep.phase_deg", 45, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "wings[0].kinematics.flap.harmonics[1].amplitude_deg", 5, &error))
      << error;
  ASSERT_TRUE(set_design_value(d, "simulation.elements", 12.4, &error)) << error;
  EXPECT_EQ(d.frequency_hz, 7.5);
  EXPECT_EQ(d.flight.speed, 9.0);
  EXPECT_EQ(d.wings[0].geometry.root_chord, 0.08);
  EXPECT_EQ(d.wings[0].kinematics.flap.harmonics[0].amplitude_deg, 25);
  EXPECT_EQ(d.wings[0].kinematics.pitch.mean_deg, 2);
  // A motion without harmonics gets its first one created; a second harmonic is appended
  // with multiple 2.
  ASSERT_EQ(d.wings[0].kinematics.sweep.harmonics.size(), 1u);
  EXPECT_EQ(d.wings[0].kinematics.sweep.harmonics[0].phase_deg, 45);
  ASSERT_EQ(d.wings[0].kinematics.flap.harmonics.size(), 2u);
  EXPECT_EQ(d.wings[0].kinematics.flap.harmonics[1].multiple, 2.0);
  EXPECT_EQ(d.simulation.elements, 12);
  // Reading back what was set; absent harmonics read as their defaults.
  EXPECT_EQ(design_value(d, "frequency_hz"), 7.5);
  EXPECT_EQ(design_value(d, "wings[0].kinematics.flap.harmonics[1].amplitude_deg"), 5);
  EXPECT_EQ(design_value(d, "simulation.elements"), 12);
  EXPECT_EQ(design_value(d, "wings[0].kinematics.sweep.harmonics[1].multiple"), 2.0);
  EXPECT_TRUE(std::isnan(design_value(d, "wings[0].geometry.spam")));
  EXPECT_TRUE(is_integer_field("simulation.elements"));
  EXPECT_FALSE(is_integer_field("frequency_hz"));
}

// The body's heave (first harmonic by its fields, or harmonics[i]) and pitch are design fields.
TEST(DesignPaths, BodyMotionFields) {
  Design d = default_design();
  std::string error;
  ASSERT_TRUE(set_design_value(d, "body_motion.heave.amplitude_m", 0.01, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "body_motion.heave.harmonics[1].phase_deg", 30, &error)) << error;
  ASSERT_TRUE(set_design_value(d, "body_motion.pitch.amplitude_deg", 4, &error)) << error;
  ASSERT_EQ(d.body.heave.size(), 2u);
  EXPECT_EQ(d.body.heave[0].amplitude_m, 0.01);
  EXPECT_EQ(d.body.heave[1].phase_deg, 30);
  EXPECT_EQ(d.body.heave[1].multiple, 2.0);
  ASSERT_EQ(d.body.pitch.harmonics.size(), 1u);
  EXPECT_EQ(d.body.pitch.harmonics[0].amplitude_deg, 4);
  EXPECT_EQ(design_value(d, "body_motion.heave.harmonics[1].phase_deg"), 30);
  EXPECT_TRUE(is_integer_field("body_motion.heave.harmonics[0].multiple"));
  EXPECT_FALSE(set_design_value(d, "body_motion.roll.amplitude_deg", 1, &error));
  EXPECT_NE(error.find("heave, pitch"), std::string::npos) << error;
  EXPECT_FALSE(set_design_value(d, "body_motion.heave.amplitude_deg", 1, &error));
  EXPECT_NE(error.find("amplitude_m"), std::string::npos) << error;
  EXPECT_FALSE(set_design_value(d, "body_motion.heave.harmonics[5].amplitude_m", 1, &error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
}

TEST(DesignPaths, UnknownPathsNameTheValidChoices) {
  Design d = default_design();
  std::string error;
  EXPECT_FALSE(set_design_value(d, "wings[0].geometry.spam", 1, &error));
  EXPECT_NE(error.find("span"), std::string::npos) << error;
  EXPECT_FALSE(set_design_value(d, "wings[3].geometry.span", 1, &error));
  EXPECT_NE(error.find("1 wings"), std::string::npos) << error;
  EXPECT_FALSE(set_design_value(d, "wings[0].kinematics.flop.amplitude_deg", 1, &error));
  EXPECT_NE(error.find("flap, sweep, pitch, twist"), std::string::npos) << error;
  EXPECT_FALSE(set_design_value(d, "wings[0].kinematics.flap.harmonics[5].amplitude_deg", 1, &error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  EXPECT_FALSE(set_design_value(d, "frequency", 1, &error));
  EXPECT_NE(error.find("frequency_hz"), std::string::npos) << error;
}

FlappingProblem thrust_problem(double lift_at_least, double max_out_of_polar = 0.05) {
  return FlappingProblem(default_design(),
                         {{"frequency_hz", 3.0, 10.0, false},
                          {"wings[0].kinematics.flap.amplitude_deg", 10.0, 45.0, false}},
                         {{"mean.thrust_N", true}, {"mean.power_W", false}},
                         {{"mean.lift_N", lift_at_least, true}, {"extremes.power_max_W", 35.0, false}},
                         max_out_of_polar);
}

TEST(FlappingProblem, ObjectivesAndConstraintsMatchTheSimulation) {
  const FlappingProblem p = thrust_problem(2.0);
  const std::vector<double> x = {6.0, 30.0};
  const opt::Evaluation e = p.evaluate(x);
  ASSERT_TRUE(e.ok) << e.failure;
  const Design d = p.design_at(x);
  EXPECT_EQ(d.frequency_hz, 6.0);
  const double thrust = output(d, "mean.thrust_N"), power = output(d, "mean.power_W");
  const double lift = output(d, "mean.lift_N"), peak = output(d, "extremes.power_max_W");
  // Maximised objectives are negated; constraints are scaled by |bound|, <= 0 when met.
  EXPECT_EQ(e.objectives[0], -thrust);
  EXPECT_EQ(e.objectives[1], power);
  EXPECT_DOUBLE_EQ(e.constraints[0], (2.0 - lift) / 2.0);
  EXPECT_DOUBLE_EQ(e.constraints[1], (peak - 35.0) / 35.0);
  EXPECT_DOUBLE_EQ(p.objective_value(0, e.objectives[0]), thrust);
  EXPECT_NEAR(p.constraint_output(0, e.constraints[0]), lift, 1e-12);
  EXPECT_NEAR(p.constraint_output(1, e.constraints[1]), peak, 1e-12);
  EXPECT_LT(e.constraints[0], 0.0) << "lift " << lift << " N exceeds 2 N here";
}

TEST(FlappingProblem, OutOfPolarDesignsFailWithTheReason) {
  // A 40 deg base pitch drives the inviscid NACA 8306 polar (+-20 deg) out of range.
  FlappingProblem p(default_design(), {{"wings[0].kinematics.pitch.mean_deg", 39.0, 40.0, false}},
                    {{"mean.thrust_N", true}}, {}, 0.05);
  const opt::Evaluation e = p.evaluate({40.0});
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.failure.find("outside the polar"), std::string::npos) << e.failure;
  EXPECT_FALSE(e.feasible());
}

TEST(FlappingProblem, InvalidDesignsFailAndBadNamesAreRefused) {
  FlappingProblem p(default_design(), {{"wings[0].geometry.root_chord", -0.01, 0.1, false}},
                    {{"mean.thrust_N", true}}, {}, 0.05);
  const opt::Evaluation e = p.evaluate({-0.01});
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.failure.find("invalid design"), std::string::npos) << e.failure;
  EXPECT_THROW(FlappingProblem(default_design(), {{"wings[0].geometry.spam", 0, 1, false}},
                               {{"mean.thrust_N", true}}, {}, 0.05),
               std::invalid_argument);
  EXPECT_THROW(FlappingProblem(default_design(), {{"frequency_hz", 1, 2, false}},
                               {{"mean.thrust", true}}, {}, 0.05),
               std::invalid_argument);
}

}  // namespace
}  // namespace flapir::study
