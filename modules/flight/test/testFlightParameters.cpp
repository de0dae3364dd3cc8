/*
 * The flight programs' name=value parameters (vpFlightParameters): names, parsing, errors, and agreement of the
 * table's ranges with the options' validate(). GPL-2.0-or-later.
 */
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/common_app/vpFlightParameters.h>
#include <visp3/core/vpException.h>

namespace {
// The parameter names of metrics.json, in order.
const std::vector<std::string> kDocumentedNames = {"target_x",
                                                   "target_y",
                                                   "target_z",
                                                   "start_x",
                                                   "start_y",
                                                   "start_z",
                                                   "start_yaw_deg",
                                                   "start_vx",
                                                   "start_vy",
                                                   "start_vz",
                                                   "r_star",
                                                   "tc_min",
                                                   "target_speed",
                                                   "target_amplitude",
                                                   "target_period",
                                                   "target_heading_deg",
                                                   "target_ramp",
                                                   "fx",
                                                   "fy",
                                                   "u0",
                                                   "v0",
                                                   "image_w",
                                                   "image_h",
                                                   "bound_w",
                                                   "bound_h",
                                                   "camera_tilt_deg",
                                                   "camera_x",
                                                   "pixel_noise",
                                                   "range_noise",
                                                   "dropout",
                                                   "dropout_burst",
                                                   "latency_steps",
                                                   "seed",
                                                   "velocity_noise",
                                                   "attitude_noise_deg",
                                                   "duration",
                                                   "dt",
                                                   "share_target_velocity",
                                                   "ibvs_lambda0",
                                                   "ibvs_lambda_inf",
                                                   "ibvs_lambda_slope",
                                                   "ibvs_ki",
                                                   "ibvs_kv",
                                                   "ibvs_katt",
                                                   "ibvs_max_speed",
                                                   "ibvs_max_tilt_deg",
                                                   "ibvs_motion_comp",
                                                   "ibvs_est_lambda0",
                                                   "ibvs_est_lambda_inf",
                                                   "ibvs_est_lambda_slope",
                                                   "ibvs_est_kv",
                                                   "ibvs_est_max_speed",
                                                   "ibvs_est_max_tilt_deg",
                                                   "ibvs_est_hold",
                                                   "ibvs_est_max_vstd",
                                                   "follow_kp",
                                                   "follow_max_speed",
                                                   "follow_kv",
                                                   "follow_ka",
                                                   "follow_max_tilt_deg",
                                                   "follow_katt",
                                                   "follow_kyaw",
                                                   "follow_hold",
                                                   "follow_max_vstd",
                                                   "nmpc_horizon",
                                                   "nmpc_max_iterations",
                                                   "nmpc_visibility_weight",
                                                   "nmpc_safety_weight",
                                                   "nmpc_actuation_delay",
                                                   "nmpc_disturbance_tau",
                                                   "nmpc_time_cap",
                                                   "est_tau",
                                                   "est_sigma_a",
                                                   "est_sigma_a_quiet",
                                                   "est_adaptive",
                                                   "est_freq_window",
                                                   "est_max_vstd",
                                                   "nmpc_standoff_k",
                                                   "nmpc_standoff_t",
                                                   "est_rest",
                                                   "est_sigma_rest",
                                                   "est_rest_entry",
                                                   "est_sigma_jh",
                                                   "est_sigma_jp",
                                                   "est_model",
                                                   "r_min",
                                                   "rate_xy_max",
                                                   "rate_z_max",
                                                   "thrust_max",
                                                   "tag_size",
                                                   "room_x_min",
                                                   "room_x_max",
                                                   "room_y_min",
                                                   "room_y_max",
                                                   "room_z_min",
                                                   "room_z_max",
                                                   "constraint",
                                                   "visibility",
                                                   "nmpc_solver",
                                                   "tag_detection"};

std::string message(vpFlightConfiguration &c, const std::string &name, const std::string &value)
{
  try {
    vpFlightParameters::set(c, name, value);
  } catch (const vpException &e) {
    return e.getStringMessage();
  }
  return "";
}
} // namespace

TEST(FlightParameters, NamesAreTheDocumentedOnesInOrder)
{
  EXPECT_EQ(vpFlightParameters::names(), kDocumentedNames);
  EXPECT_TRUE(vpFlightParameters::isChoice("constraint"));
  EXPECT_FALSE(vpFlightParameters::isChoice("r_star"));
  EXPECT_FALSE(vpFlightParameters::isChoice("no_such_name"));
}

TEST(FlightParameters, SetWritesTheTypedField)
{
  vpFlightConfiguration c = vpFlightConfiguration::preset("gate");
  vpFlightParameters::set(c, "r_star=2.5");
  EXPECT_EQ(c.scenario.simulation.rStar, 2.5);
  vpFlightParameters::set(c, "latency_steps", "2");
  EXPECT_EQ(c.scenario.camera.latencySteps, 2u);
  vpFlightParameters::set(c, "nmpc_horizon", "30");
  EXPECT_EQ(c.controllers.nmpc.task.horizon, 30u);
  vpFlightParameters::set(c, "constraint", "distance");
  EXPECT_EQ(c.controllers.nmpc.task.constraint, vpServoNMPCConfig::CONSTRAINT_DISTANCE);
  vpFlightParameters::set(c, "nmpc_solver", "ceres");
  EXPECT_EQ(c.controllers.nmpc.task.solver, vpServoNMPCConfig::SOLVER_CERES);
  vpFlightParameters::set(c, "est_tau", "0.5");
  EXPECT_EQ(c.controllers.nmpc.estimator.tau, 0.5);
  vpFlightParameters::set(c, "est_max_vstd", "2");
  EXPECT_EQ(c.controllers.nmpc.maxPredictionVelocityStd, 2.0);
  vpFlightParameters::set(c, "ibvs_max_tilt_deg", "30");
  EXPECT_NEAR(c.controllers.ibvs.maxTilt, 30.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(vpFlightParameters::get(c, "ibvs_max_tilt_deg"), "30");
  vpFlightParameters::set(c, "follow_kp", "1.5");
  EXPECT_EQ(c.controllers.follow.positionGain, 1.5);
  vpFlightParameters::set(c, "follow_max_tilt_deg", "30");
  EXPECT_NEAR(c.controllers.follow.maxTilt, 30.0 * M_PI / 180.0, 1e-15);
  vpFlightParameters::set(c, "ibvs_est_kv", "3");
  EXPECT_EQ(c.controllers.ibvsEst.velocityGain, 3.0);
  EXPECT_EQ(c.controllers.ibvs.velocityGain, vpQuadrotorIbvsGains().velocityGain); // the IBVS's own gain unchanged
  vpFlightParameters::set(c, "tag_detection", "full");
  EXPECT_EQ(c.scenario.camera.tagDetection, vpCameraSensorModelOptions::TAG_DETECTION_FULL);
  // Unset optionals: the principal point resolves to the image centre, the room and the vehicle-derived actuation
  // delay are null; the NMPC's settings show the library's defaults.
  EXPECT_EQ(vpFlightParameters::get(c, "u0"), "376");
  vpFlightParameters::set(c, "image_w", "640");
  EXPECT_EQ(vpFlightParameters::get(c, "u0"), "320");
  EXPECT_EQ(vpFlightParameters::get(c, "room_x_min"), "null");
  EXPECT_EQ(vpFlightParameters::get(c, "nmpc_actuation_delay"), "null");
  EXPECT_EQ(vpFlightParameters::get(c, "nmpc_visibility_weight"), "300000");
  EXPECT_EQ(vpFlightParameters::get(vpFlightConfiguration::preset("gate"), "nmpc_solver"), "structured");
  EXPECT_EQ(vpFlightParameters::get(vpFlightConfiguration::preset("experiment"), "room_y_min"), "-2.15");
}

TEST(FlightParameters, BadInputNamesTheParameterAndLeavesTheConfigurationUnchanged)
{
  vpFlightConfiguration c = vpFlightConfiguration::preset("gate");
  EXPECT_NE(message(c, "no_such_name", "1").find("unknown parameter 'no_such_name'"), std::string::npos);
  for (const char *bad : {"abc", "1.5x", "", "nan", "inf", "-1", "0"}) {
    const std::string m = message(c, "r_star", bad);
    EXPECT_NE(m.find("parameter 'r_star'"), std::string::npos) << bad << ": " << m;
  }
  EXPECT_EQ(c.scenario.simulation.rStar, 2.0); // unchanged
  EXPECT_NE(message(c, "latency_steps", "1.5").find("must be an integer"), std::string::npos);
  EXPECT_NE(message(c, "dropout", "1.5").find("allowed [0, 0.99]"), std::string::npos);
  EXPECT_NE(message(c, "constraint", "maybe").find("expected ttc|distance|none"), std::string::npos);
  EXPECT_EQ(c.controllers.nmpc.task.constraint, vpServoNMPCConfig::CONSTRAINT_TTC);
  EXPECT_THROW(vpFlightParameters::set(c, "r_star"), vpException); // no '='
  EXPECT_THROW(vpFlightParameters::set(c, "=2"), vpException);     // no name
  EXPECT_THROW(vpFlightConfiguration::preset("nowhere"), vpException);
}

// Cross-field rules are the options' validate(): the bound inside the image, r_min below r* under the distance
// constraint.
TEST(FlightParameters, ConfigurationValidateChecksAcrossFields)
{
  vpFlightConfiguration c = vpFlightConfiguration::preset("experiment");
  EXPECT_NO_THROW(c.validate());
  vpFlightParameters::set(c, "constraint=distance");
  vpFlightParameters::set(c, "r_min=2"); // not below r* = 2
  EXPECT_THROW(c.validate(), vpException);
  vpFlightParameters::set(c, "r_min=1.5");
  EXPECT_NO_THROW(c.validate());
  vpFlightParameters::set(c, "bound_w=1281");
  try {
    c.validate();
    FAIL() << "bound wider than the image accepted";
  } catch (const vpException &e) {
    EXPECT_NE(e.getStringMessage().find("bound_w"), std::string::npos) << e.getStringMessage();
  }
}

// Every preset's own value of every parameter is accepted back by the table (a default outside its range could
// not be restated with --set, nor replayed from a metrics.json).
TEST(FlightParameters, EveryPresetValueIsInsideItsRange)
{
  int checked = 0;
  for (const char *preset : {"stationary", "moving", "gate", "experiment"}) {
    const vpFlightConfiguration c0 = vpFlightConfiguration::preset(preset);
    for (const std::string &name : vpFlightParameters::names()) {
      const std::string value = vpFlightParameters::get(c0, name);
      if (value == "null")
        continue; // an unset optional (derived from other settings)
      vpFlightConfiguration c = c0;
      EXPECT_NO_THROW(vpFlightParameters::set(c, name, value)) << preset << ": " << name << "=" << value;
      EXPECT_EQ(vpFlightParameters::get(c, name), value) << preset << ": " << name;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

// Every value the table accepts at the ends of its range, the options' validate() accepts too, and a value just
// outside is refused by the table (the two range definitions agree at the accepted ends).
TEST(FlightParameters, TableRangesAgreeWithTheOptionsValidate)
{
  const std::vector<std::string> coupled = {
      "image_w",    "image_h",    "bound_w",    "bound_h",    "room_x_min",           "room_x_max",
      "room_y_min", "room_y_max", "room_z_min", "room_z_max", "nmpc_actuation_delay", // delay <= dt
      "fx",         "fy", // a field of view in [1, 170] deg with image_w / image_h
      "r_min"};           // r_min + the safety-distance margin < r_star (vpQuadrotorNMPCController::makeConfig)
  int checked = 0;
  for (const std::string &name : vpFlightParameters::names()) {
    if (vpFlightParameters::isChoice(name) || std::find(coupled.begin(), coupled.end(), name) != coupled.end())
      continue;
    // The help line "name=value  [lo, hi]  ..." carries the table's range.
    const std::string help = vpFlightParameters::help(vpFlightConfiguration::preset("stationary"));
    const size_t at = help.find("  " + name + "=");
    ASSERT_NE(at, std::string::npos) << name;
    const size_t open = help.find_first_of("[(", help.find(' ', at + 2)), comma = help.find(',', open),
                 close = help.find(']', comma);
    const bool loOpen = help[open] == '(';
    const double lo = std::stod(help.substr(open + 1, comma - open - 1)),
                 hi = std::stod(help.substr(comma + 1, close - comma - 1));
    for (double v : {lo, hi}) {
      if (v == lo && loOpen)
        continue;
      vpFlightConfiguration c = vpFlightConfiguration::preset("stationary");
      std::ostringstream os;
      os.precision(17);
      os << v;
      ASSERT_NO_THROW(vpFlightParameters::set(c, name, os.str())) << name << "=" << v;
      EXPECT_NO_THROW(c.validate()) << name << "=" << v;
      ++checked;
    }
    vpFlightConfiguration c = vpFlightConfiguration::preset("stationary");
    const double outside = hi + (hi == 0 ? 1.0 : std::fabs(hi) * 1e-6);
    std::ostringstream os;
    os.precision(17);
    os << outside;
    EXPECT_THROW(vpFlightParameters::set(c, name, os.str()), vpException) << name << "=" << outside;
  }
  EXPECT_GT(checked, 60);
}

// A focal length makes a camera only with its image side: the field of view 2 atan(w / (2 fx)) must lie in [1, 170]
// deg. The ends computed here from the pinhole model are accepted just inside and refused just outside, naming the
// parameters.
TEST(FlightParameters, FocalLengthsGiveAPlausibleFieldOfView)
{
  const double w = 752.0, toRad = M_PI / 180.0;
  const double fWide = 0.5 * w / std::tan(0.5 * 170.0 * toRad), fNarrow = 0.5 * w / std::tan(0.5 * 1.0 * toRad);
  for (const double f : {fWide * 1.0001, fNarrow * 0.9999}) {
    vpFlightConfiguration c = vpFlightConfiguration::preset("stationary");
    vpFlightParameters::set(c, "image_w", "752");
    c.scenario.camera.fx = f;
    EXPECT_NO_THROW(c.validate()) << "fx = " << f;
  }
  for (const double f : {fWide * 0.9999, fNarrow * 1.0001}) {
    vpFlightConfiguration c = vpFlightConfiguration::preset("stationary");
    vpFlightParameters::set(c, "image_w", "752");
    c.scenario.camera.fx = f;
    try {
      c.validate();
      ADD_FAILURE() << "fx = " << f << " accepted";
    } catch (const vpException &e) {
      EXPECT_NE(e.getStringMessage().find("'fx'"), std::string::npos) << e.getStringMessage();
      EXPECT_NE(e.getStringMessage().find("image_w = 752"), std::string::npos) << e.getStringMessage();
    }
  }
}
