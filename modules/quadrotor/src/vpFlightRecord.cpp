#include <visp3/quadrotor/vpFlightRecord.h>

#include <cmath>
#include <iomanip>
#include <ostream>

double vpFlightRecord::speed() const
{
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double vpFlightRecord::relativeSpeed() const
{
  const double a = v[0] - targetVel[0], b = v[1] - targetVel[1], c = v[2] - targetVel[2];
  return std::sqrt(a * a + b * b + c * c);
}

std::vector<std::string> vpFlightRecord::csvColumns()
{
  return {"t",        "x",          "y",          "z",          "vx",
          "vy",       "vz",         "qx",         "qy",         "qz",
          "qw",       "roll",       "pitch",      "yaw",        "wx",
          "wy",       "wz",         "thrust",     "target_x",   "target_y",
          "target_z", "target_vx",  "target_vy",  "target_vz",  "true_in_front",
          "true_u",   "true_v",     "true_range", "meas_valid", "meas_u",
          "meas_v",   "meas_range", "cmd_c",      "cmd_wx",     "cmd_wy",
          "cmd_wz",   "solve_ms",   "solve_ok"};
}

void vpFlightRecord::writeCsv(std::ostream &os, const std::vector<vpFlightRecord> &log)
{
  const std::vector<std::string> cols = csvColumns();
  for (size_t i = 0; i < cols.size(); ++i)
    os << (i ? "," : "") << cols[i];
  os << "\n" << std::setprecision(10);
  for (const vpFlightRecord &r : log) {
    os << r.t;
    for (double x : r.p)
      os << "," << x;
    for (double x : r.v)
      os << "," << x;
    for (double x : r.q)
      os << "," << x;
    for (double x : r.rpy)
      os << "," << x;
    for (double x : r.w)
      os << "," << x;
    os << "," << r.thrust;
    for (double x : r.target)
      os << "," << x;
    for (double x : r.targetVel)
      os << "," << x;
    os << "," << (r.trueInFront ? 1 : 0) << "," << r.trueU << "," << r.trueV << "," << r.trueRange;
    os << "," << (r.measValid ? 1 : 0) << "," << r.measU << "," << r.measV << "," << r.measRange;
    for (double x : r.cmd)
      os << "," << x;
    os << "," << r.solveMs << "," << (r.solveOk ? 1 : 0) << "\n";
  }
}
