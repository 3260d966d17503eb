// jointdyn/pipeline/design_map.hpp: the data of `jointdyn design --plot`: a design's objective over
// its box on log axes, where it is feasible, the feasible region's boundary and the optimum. Plain
// data only; cli/design_command.cpp turns it into the gnuplot script.
#pragma once
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "design/optimize.hpp"

namespace jointdyn::pipeline {

struct DesignMapOptions {
  int points_2d = 90;   //!< grid points per axis of a two-variable map (log-spaced)
  int points_1d = 600;  //!< grid points of a one-variable map (log-spaced)
};

struct DesignMap {
  std::string joint;           //!< joint name
  std::string objective_name;  //!< e.g. peak:paper (unit: dB for peak:*, else rad/s)
  std::string x_name;          //!< design variable on the x axis (B when it is varied)
  std::string y_name;          //!< on the y axis (n when it is varied); "" for a one-variable map
  std::vector<double> xs;      //!< x axis values (log-spaced over the variable's box)
  std::vector<double> ys;      //!< y axis values (one value, the fixed one, for a one-variable map)
  std::vector<double> objective;  //!< row-major [iy * xs.size() + ix], as evaluated (may be non-finite)
  std::vector<char> feasible;     //!< same layout: 1 where every constraint holds
  //! (log10 x, log10 y) half-way between each pair of grid neighbours (along x, then along y)
  //! where feasibility changes: the feasible region's boundary. Two-variable maps only.
  std::vector<std::array<double, 2>> boundary_log10;
  double optimum_x = std::numeric_limits<double>::quiet_NaN();          //!< the search's x
  double optimum_y = std::numeric_limits<double>::quiet_NaN();          //!< NaN for a one-variable map
  double optimum_objective = std::numeric_limits<double>::quiet_NaN();  //!< the search's objective
  bool two_variables() const { return !y_name.empty(); }
};

//! The map of one joint's design around its optimum (the summary of design::optimize on the
//! problem): over (B, n) when both are varied, else the first two variables, other variables at
//! the optimum; over the one variable when there is one. nullopt when the search found no design.
std::optional<DesignMap> design_map(const design::DesignProblem& problem, const design::DesignSummary& summary,
                                    const DesignMapOptions& options = {});

}  // namespace jointdyn::pipeline
