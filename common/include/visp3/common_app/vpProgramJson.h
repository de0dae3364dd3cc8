/*
 * ViSP extension: model-predictive spherical IBVS on SO(3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
/*!
  \file vpProgramJson.h
  \brief JSON output of the programs (nlohmann-json): numbers with a stated precision, key order as written.
*/
#ifndef VP_PROGRAM_JSON_H
#define VP_PROGRAM_JSON_H

#include <nlohmann/json.hpp>

#include <string>

//! A JSON object that keeps its keys in insertion order (the order the files document).
using vpJson = nlohmann::ordered_json;

/*!
  \e v with \e digits significant digits: the number `std::ostream << std::setprecision(digits) << v` writes (so a
  file keeps the values of its earlier hand-written form); an integer when that text is one ("0", "2"); null when \e v
  is not finite.
*/
vpJson vpJsonNumber(double v, int digits = 6);

/*!
  The JSON value of a number given as text: an integer when the text is one ("3" -> 3), else the double it denotes
  ("0.05" -> 0.05); "null" is null (an unset optional value); any other text that is not a number stays a string.
*/
vpJson vpJsonFromText(const std::string &text);

/*!
  \e j as the programs' JSON files are laid out, with a final newline: one object member per line, indented by two
  spaces; an array of numbers, strings or literals on one line (`"bMc": [0, 0, 1, 0.1, ...]`); an array of objects or
  arrays one element per line.
*/
std::string vpJsonText(const vpJson &j);

//! \e j on one line with `", "` between members and `": "` after keys, e.g. `{"id": 3, "bearing": [0, 0, 1]}`.
std::string vpJsonLine(const vpJson &j);

/*!
  Reads and parses the JSON file \e path, a regular file of bounded size (vpReadInputFile()).
  \exception vpException::ioError naming the file when it cannot be read or is not valid JSON.
*/
vpJson vpReadJsonFile(const std::string &path);

#endif
