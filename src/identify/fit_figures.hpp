// jointdyn/identify/fit_figures.hpp: INTERNAL to identify. The per-record and per-channel figures
// of a fit at its solution: simulated outputs, fit percent, rms and noise per channel and record,
// and the totals pooled over records.
#pragma once
#include <vector>

#include "identify/fit.hpp"
#include "identify/fit_problem.hpp"

namespace jointdyn::identify::internal {

//! Simulated outputs [record][channel][sample] at the problem's current values. Moves each
//! record's profiled q0 (its optimum for this theta) into the extra block and the position
//! channels: call after the Jacobian (the centred residual does not depend on it).
std::vector<std::vector<std::vector<double>>> simulate_at_solution(FitProblem& problem);

//! s->records, s->frf_channels and s->totals from the simulations (moved out of sims).
void record_figures(const std::vector<FrequencyMeasurement>& frf, const FitProblem& problem,
                    std::vector<std::vector<std::vector<double>>> sims, const FitOptions& o, FitSummary* s);

}  // namespace jointdyn::identify::internal
