/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpProgramArgs.h
  \brief Strict parsing of numeric command-line values: the whole text must be the number, and it must lie in range.
*/
#ifndef VP_PROGRAM_ARGS_H
#define VP_PROGRAM_ARGS_H

#include <string>

//! \e x with the fewest significant digits (6 to 17) that read back as \e x: bounds and values in messages.
std::string vpNumberText(double x);

/*!
  The value of option \e opt as a finite number in [lo, hi].
  \exception vpException::badValue naming the option and the text when \e text is not entirely a finite number
  (e.g. "30deg", "", "nan", " 1", "0,5"; the strict number of vpStrictNumber()) or is out of range (the bounds
  printed exactly, vpNumberText()).
*/
double vpParseNumber(const std::string &opt, const std::string &text, double lo, double hi);

/*!
  The value of option \e opt as an integer in [lo, hi] (decimal, no fraction: "2.5", "1e3", "5xyz" are refused).
  \exception vpException::badValue naming the option and the text.
*/
long long vpParseInteger(const std::string &opt, const std::string &text, long long lo, long long hi);

#endif
