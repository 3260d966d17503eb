// tests/pipeline_arm_simulation_test.cpp: pipeline::simulate_arm on the closed-form two-link arm:
// the request checked against the arm (unknown joint, bad numbers, negative duration), the steps
// and gains applied, and the JSON / CSV it states.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <variant>

#include "core/error.hpp"
#include "io/render/gnuplot_chart.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/figures.hpp"
#include "two_link_closed_form.hpp"

namespace jointdyn::pipeline {
namespace {

std::vector<analysis::JointServo> drives() {
  std::vector<analysis::JointServo> d(2);
  const char* names[] = {"shoulder", "elbow"};
  for (int j = 0; j < 2; ++j) {
    d[j].motor.name = names[j];
    d[j].motor.motor_inertia_kg_m2 = 200e-6;
    d[j].motor.resistance_ohm = 2.1;
    d[j].motor.inductance_H = 2e-3;
    d[j].motor.torque_constant_Nm_per_A = d[j].motor.back_emf_V_s_per_rad = 0.228;
    d[j].motor.gear_ratio = 100.0;
  }
  return d;
}

std::string error_of(const ArmSimulateRequest& r) {
  const test::TwoLinkClosedForm arm(test::TwoLinkParams{});
  try {
    simulate_arm(arm, drives(), r);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PipelineArmSimulation, BadRequestsNameTheFlagAndWhatIsExpected) {
  ArmSimulateRequest r;
  r.steps = {"wrist=0.5"};
  std::string e = error_of(r);
  EXPECT_NE(e.find("--step wrist=0.5: unknown joint 'wrist'"), std::string::npos) << e;
  EXPECT_NE(e.find("shoulder, elbow"), std::string::npos) << e;
  r.steps = {"elbw=0.5"};
  EXPECT_NE(error_of(r).find("did you mean 'elbow'"), std::string::npos) << error_of(r);
  r.steps = {"elbow=abc"};
  EXPECT_NE(error_of(r).find("'abc' is not a finite number"), std::string::npos) << error_of(r);
  r.steps = {"0.5"};
  EXPECT_NE(error_of(r).find("expected JOINT=RAD"), std::string::npos) << error_of(r);
  r.steps = {"elbow=0.1", "elbow=0.2"};
  EXPECT_NE(error_of(r).find("stepped twice"), std::string::npos) << error_of(r);
  r.steps = {"elbow=0.1"};
  r.duration_s = -1.0;
  EXPECT_NE(error_of(r).find("--duration -1: need a simulated time > 0"), std::string::npos) << error_of(r);
  r.duration_s = 1.0;
  r.q0_rad = {0.1, 0.2, 0.3};
  EXPECT_NE(error_of(r).find("--q: 3 angles for an arm of 2 joints"), std::string::npos) << error_of(r);
  r.q0_rad = {};
  r.loop_gains = {"elbow=nan"};
  EXPECT_NE(error_of(r).find("--loop-gain elbow=nan"), std::string::npos) << error_of(r);
  r.loop_gains = {};
  r.sample_rate_hz = -1.0;
  EXPECT_NE(error_of(r).find("--sample-rate -1"), std::string::npos) << error_of(r);
}

TEST(PipelineArmSimulation, StepsGainsAndOutputs) {
  const test::TwoLinkClosedForm arm(test::TwoLinkParams{});
  ArmSimulateRequest r;
  r.steps = {"shoulder=0.4"};
  r.q0_rad = {0.2, 0.5};
  r.duration_s = 0.5;
  r.sample_rate_hz = 1000.0;
  r.gravity = false;
  r.loop_gains = {"200", "elbow=150"};  // all joints 200 V/rad, then the elbow 150
  const ArmSimulateResult s = simulate_arm(arm, drives(), r);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.drives[0].loop_gain_V_per_rad, 200.0);
  EXPECT_EQ(s.drives[1].loop_gain_V_per_rad, 150.0);
  ASSERT_EQ(s.joints.size(), 2u);
  EXPECT_DOUBLE_EQ(s.joints[0].q_ref_rad, 0.6);
  EXPECT_DOUBLE_EQ(s.joints[1].q_ref_rad, 0.5);
  EXPECT_EQ(s.coupled.samples(), 501u);
  // The stepped shoulder settles in both runs; the still elbow is deflected only in the coupled one.
  EXPECT_LT(s.joints[0].coupled.settling_s, 0.5);
  EXPECT_LT(s.joints[0].independent.settling_s, 0.5);
  EXPECT_GT(s.joints[1].coupled.max_error_rad, 1e-6);
  EXPECT_EQ(s.joints[1].independent.max_error_rad, 0.0);
  EXPECT_GT(s.joints[1].coupling_torque_ratio_max, s.joints[0].coupling_torque_ratio_max);
  EXPECT_NEAR(s.joints[1].prediction_error_rad, s.joints[1].coupled.max_error_rad, 1e-12);
  EXPECT_DOUBLE_EQ(s.coupled.V_V(0, 0), 200.0 * 0.4) << "V = Kp (q_ref - q) at t = 0";

  const io::Json j = arm_simulation_json(s);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["joints"][1]["name"], "elbow");
  EXPECT_TRUE(j["joints"][1]["coupled"].contains("settling_s"));
  EXPECT_TRUE(j["joints"][1]["coupled"]["settling_s"].is_null()) << "no step: settling undefined";
  EXPECT_DOUBLE_EQ(j["joints"][0]["coupling_torque_ratio_max"].get<double>(), s.joints[0].coupling_torque_ratio_max);

  const std::string csv = arm_simulation_csv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time_s,shoulder_position_rad,shoulder_velocity_rad_s,shoulder_current_A,shoulder_voltage_V,"
            "elbow_position_rad,elbow_velocity_rad_s,elbow_current_A,elbow_voltage_V,"
            "shoulder_independent_position_rad,elbow_independent_position_rad,"
            "shoulder_reference_rad,shoulder_command_V,elbow_reference_rad,elbow_command_V");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 502);
  // The step plot (pipeline/figures.hpp, drawn by io/render/gnuplot_chart): per joint the coupled and
  // independent positions and the reference against time.
  const Figure f = arm_step_figure(s);
  ASSERT_EQ(f.panels.size(), 2u);
  const auto& p = std::get<io::LineChart>(f.panels[0]);
  EXPECT_EQ(p.title, "shoulder");
  ASSERT_EQ(p.series.size(), 3u);
  EXPECT_EQ(p.series[0].label, "coupled");
  EXPECT_EQ(p.series[1].label, "independent");
  EXPECT_TRUE(p.series[1].dashed);
  EXPECT_EQ(p.series[2].label, "reference");
  ASSERT_EQ(p.series[0].x.size(), 501u);
  EXPECT_DOUBLE_EQ(p.series[0].y[0], 0.2) << "the shoulder starts 0.4 rad below its 0.6 rad reference";
  EXPECT_DOUBLE_EQ(p.series[1].y[250], s.independent.q_rad(250, 0));
  EXPECT_DOUBLE_EQ(p.series[2].y.back(), 0.6);
  EXPECT_DOUBLE_EQ(std::get<io::LineChart>(f.panels[1]).series[0].y[300], s.coupled.q_rad(300, 1)) << "elbow";
  const io::PlotJob job = io::gnuplot_job(f.panels, f.title);
  EXPECT_NE(job.script.find("set title 'elbow'"), std::string::npos) << job.script;
  EXPECT_NE(job.script.find("set ylabel 'position [rad]'"), std::string::npos);
  EXPECT_NE(job.script.find("'panel0.dat' index 1 using 1:2 with lines lw 2 lc rgb '#ff0000' dt 2 title 'independent'"),
            std::string::npos) << job.script;
  ASSERT_EQ(job.data.size(), 2u);
  EXPECT_EQ(job.data[0].second.substr(0, job.data[0].second.find('\n')), "0 0.2");
}

// A coupled run that stopped early (the integrator gave up at 0.02 s of 0.5 s) did not run to
// --duration: an unsettled step is "not settled within 0.02 s", and JSON's settled is null, not
// false (whether it would have settled by 0.5 s is unknown).
TEST(PipelineArmSimulation, AStepInARunThatStoppedEarlyIsNotCalledUnsettledAtDuration) {
  const test::TwoLinkClosedForm arm(test::TwoLinkParams{});
  ArmSimulateRequest r;
  r.steps = {"shoulder=0.4"};
  r.duration_s = 0.5;
  r.sample_rate_hz = 1000.0;
  r.gravity = false;
  r.loop_gains = {"200"};
  ArmSimulateResult s = simulate_arm(arm, drives(), r);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_TRUE(std::isfinite(s.joints[0].coupled.settling_s));
  // As the integrator leaves it after giving up at t = 0.02 s.
  s.coupled.status = analysis::OdeStatus::TooManySteps;
  s.coupled.t_s.resize(21);
  s.message = "the coupled integration stopped at t = 0.02 s";
  s.joints[0].coupled.settling_s = std::numeric_limits<double>::infinity();
  const std::string text = arm_simulation_text(s);
  EXPECT_NE(text.find("not settled within 0.02 s"), std::string::npos) << text;
  EXPECT_EQ(text.find("not settled within 0.5 s"), std::string::npos) << text;
  EXPECT_NE(text.find("the coupled run at 0.02 s"), std::string::npos) << text;
  const io::Json j = arm_simulation_json(s);
  EXPECT_EQ(j["status"], "stopped");
  EXPECT_TRUE(j["joints"][0]["coupled"]["settled"].is_null()) << j["joints"][0].dump();
  EXPECT_EQ(j["joints"][0]["independent"]["settled"], true) << "the independent run is complete";
}

}  // namespace
}  // namespace jointdyn::pipeline
