#include "vpTargetInteractingModels.h"

#include <algorithm>
#include <cmath>

namespace vpTargetEstimation {
void InteractingModels::configure(const vpTargetMotionEstimatorConfig &cfg, const ModelBank &bank)
{
  const int nm = bank.size();
  const double pSwitch = -std::expm1(-cfg.modeSwitchRate * cfg.dt);
  const double pRest = -std::expm1(-cfg.restEntryRate * cfg.dt);
  const int restIndex = bank.restIndex();
  const int n = restIndex >= 0 ? nm - 1 : nm;
  for (int i = 0; i < kMaxModels; ++i) {
    double leave = 0.0;
    for (int j = 0; j < kMaxModels; ++j) {
      m_Pi[i][j] = 0.0;
      if (i != j && i < nm && j < nm) {
        m_Pi[i][j] = j == restIndex ? pRest : pSwitch / (i == restIndex ? n : n - 1);
        leave += m_Pi[i][j];
      }
    }
    m_Pi[i][i] = 1.0 - leave;
  }
}

void InteractingModels::initialProbabilities(const ModelBank &bank, double *mu)
{
  const int nModels = bank.size();
  int nManoeuvring = 0; // the manoeuvring models the bank admits now
  for (int j = 0; j < nModels; ++j)
    nManoeuvring += bank.model(j).manoeuvring && bank.admits(j) ? 1 : 0;
  for (int j = 0; j < nModels; ++j)
    mu[j] = nModels == 1 ? 1.0
            : !bank.admits(j)
                ? 0.0
                : (bank.model(j).manoeuvring ? priorManoeuvre / nManoeuvring
                                             : (bank.model(j).kind == ModelSpec::REST ? 0.0 : 1.0 - priorManoeuvre));
}

void InteractingModels::predict(const ModelBank &bank, const StepRecord &from, const Vec3 &u, StepRecord &to) const
{
  const int nModels = bank.size();
  if (nModels == 1) {
    const Mat12 &Phi = bank.transition(0);
    to.xm[0] = Phi * from.xm[0];
    to.xm[0].head<3>() -= u;
    to.Pm[0] = Phi * from.Pm[0] * Phi.transpose() + bank.processNoise(0);
    to.Pm[0] = 0.5 * (to.Pm[0] + to.Pm[0].transpose());
    to.mu[0] = 1.0;
    to.mu[1] = 0.0;
  } else {
    double c[kMaxModels];
    for (int j = 0; j < nModels; ++j) {
      c[j] = 0.0;
      if (bank.admits(j))
        for (int i = 0; i < nModels; ++i)
          c[j] += m_Pi[i][j] * from.mu[i];
      Vec12 x0 = Vec12::Zero();
      Mat12 P0 = Mat12::Zero();
      if (c[j] > 1e-300) {
        double w[kMaxModels];
        for (int i = 0; i < nModels; ++i) {
          w[i] = m_Pi[i][j] * from.mu[i] / c[j];
          x0 += w[i] * from.xm[i];
        }
        for (int i = 0; i < nModels; ++i) {
          const Vec12 di = from.xm[i] - x0;
          P0 += w[i] * (from.Pm[i] + di * di.transpose());
        }
      } else { // no probability flows into model j: it keeps its own estimate
        x0 = from.xm[j];
        P0 = from.Pm[j];
      }
      if (!bank.model(j).hasJerk()) { // an acceleration model carries no jerk: drop what the mixing brought in
        x0.tail<3>().setZero();
        P0.bottomRows<3>().setZero();
        P0.rightCols<3>().setZero();
      }
      const Mat12 &Phi = bank.transition(j);
      to.xm[j] = Phi * x0;
      to.xm[j].head<3>() -= u;
      to.Pm[j] = Phi * P0 * Phi.transpose() + bank.processNoise(j);
      to.Pm[j] = 0.5 * (to.Pm[j] + to.Pm[j].transpose());
    }
    double sc = 0.0;
    for (int j = 0; j < nModels; ++j)
      sc += c[j];
    for (int j = 0; j < nModels; ++j)
      to.mu[j] = c[j] / sc;
  }
  combine(nModels, to);
  to.hasState = true;
}

void InteractingModels::combine(int n, StepRecord &e)
{
  if (n == 1) {
    e.x = e.xm[0];
    e.P = e.Pm[0];
    return;
  }
  e.x.setZero();
  for (int j = 0; j < n; ++j)
    e.x += e.mu[j] * e.xm[j];
  e.P.setZero();
  for (int j = 0; j < n; ++j) {
    const Vec12 d = e.xm[j] - e.x;
    e.P += e.mu[j] * (e.Pm[j] + d * d.transpose());
  }
  e.P = 0.5 * (e.P + e.P.transpose());
}

void InteractingModels::updateProbabilities(int n, const double *logLik, double *mu)
{
  if (n <= 1)
    return;
  double lmax = logLik[0];
  for (int j = 1; j < n; ++j)
    lmax = std::max(lmax, logLik[j]);
  double w[kMaxModels], sw = 0.0;
  for (int j = 0; j < n; ++j) {
    w[j] = mu[j] * std::exp(logLik[j] - lmax);
    sw += w[j];
  }
  if (sw > 0.0)
    for (int j = 0; j < n; ++j)
      mu[j] = w[j] / sw;
}
} // namespace vpTargetEstimation
