/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpFlightParameters.h
  \brief The flight programs' `name=value` parameters (the `--set` of the scenario runner, nmpc-montecarlo and the
  recorder): one table of (name, field, range, help) mapping each name onto a field of the typed options.
*/
#ifndef VP_FLIGHT_PARAMETERS_H
#define VP_FLIGHT_PARAMETERS_H

#include <string>
#include <utility>
#include <vector>

#include <visp3/flight/vpQuadrotorControllerFactory.h>
#include <visp3/quadrotor/vpQuadrotorScenarioOptions.h>

/*!
  Everything a flight program configures by name: the scenario (simulation, camera, target) and the controllers'
  options (IBVS gains, NMPC, target estimator).
*/
struct vpFlightConfiguration
{
  vpQuadrotorScenarioOptions scenario;
  vpQuadrotorControllerOptions controllers;

  //! The preset \e scenarioName with the controllers' defaults. \exception vpException::badValue on an unknown name.
  static vpFlightConfiguration preset(const std::string &scenarioName);
  //! Validates the scenario and the controllers' options against it. \exception vpException::badValue.
  void validate() const;
};

/*!
  \brief The table of the flight parameters. Each parameter is one line of the table in vpFlightParameters.cpp:
  its name, the field it sets, its range and its help; metrics.json and the runner's `-h` list the parameters in
  the table's order.

  \code
  vpFlightConfiguration c = vpFlightConfiguration::preset("gate");
  vpFlightParameters::set(c, "pixel_noise=1.5"); // c.scenario.camera.pixelNoise = 1.5
  c.validate();
  \endcode
*/
class vpFlightParameters
{
public:
  //! Every parameter name, in the table's order.
  static std::vector<std::string> names();
  //! True for a choice parameter (constraint, visibility, ...), false for a numeric one or an unknown name.
  static bool isChoice(const std::string &name);
  /*!
    Sets parameter \e name of \e c from its text \e value.
    \exception vpException::badValue naming the parameter if it is unknown or the value is not acceptable (not a
    number, non-finite, out of range, not an integer where one is needed, not one of the choices); \e c is then
    unchanged. Cross-field checks are vpFlightConfiguration::validate()'s.
  */
  static void set(vpFlightConfiguration &c, const std::string &name, const std::string &value);
  //! set() from "name=value". \exception vpException::badValue also when there is no '=' or no name.
  static void set(vpFlightConfiguration &c, const std::string &nameValue);
  //! Value of \e name as text (numbers with 12 significant digits, "null" for an unset optional one).
  static std::string get(const vpFlightConfiguration &c, const std::string &name);
  //! (name, value as text) of every parameter in the table's order: effective values (u0, v0 resolved).
  static std::vector<std::pair<std::string, std::string>> effective(const vpFlightConfiguration &c);
  //! One line per parameter: name, value in \e c (the default), range or choices, help.
  static std::string help(const vpFlightConfiguration &c);
};

#endif
