// jointdyn/analysis/loop_report.hpp: every stability figure of one open loop, in one call.
#pragma once
#include "analysis/closed_loop.hpp"
#include "analysis/margins.hpp"
#include "analysis/peak_gain.hpp"

namespace jointdyn::analysis {

struct LoopReport {
  Margins margins;
  PeakGain peak;
  ClosedLoopFigures closed_loop;
};

LoopReport analyze(const model::TransferFunction& g, const MarginOptions& margins, const PeakOptions& peak);

//! The paper's design rule (section 3.3): peak gain >> 0 (taken as > 20 dB, a factor 10),
//! both margins exist (finite, inside the band), and PM in degrees > GM in dB. It compares
//! degrees with decibels: the paper's rule, not an engineering one.
bool paper_rule(const LoopReport& r, double peak_min_dB = 20.0);
//! Sound practice: closed loop stable, GM >= min_gm_dB and PM >= min_pm_deg.
bool engineering_rule(const LoopReport& r, double min_gm_dB, double min_pm_deg);

}  // namespace jointdyn::analysis
