// jointdyn/io/data/simulation_files.hpp: the files of `jointdyn simulate`: the voltage CSV it may read
// as input, the record CSV it writes (numbers "%.10g") and the record's truth file (a joint config,
// configs/README.md, plus a meta: block saying how the record was made). Formatting only: the
// record itself comes from pipeline/simulate.hpp.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "model/joint.hpp"

namespace jointdyn::io {

//! An input CSV's time and voltage columns (time_s/time, voltage_V/voltage).
struct VoltageInput {
  std::vector<double> t_s;        //!< strictly increasing
  std::vector<double> voltage_V;  //!< the input at each time
};

//! Read an input CSV. InputErrors name file:line: missing columns, fewer than 2 rows, a time
//! that does not increase.
VoltageInput read_voltage_input(const std::string& path);

//! A table as CSV text: the header line, then one line per row, every cell "%.10g".
//! columns[c][r]; every column has the same length.
std::string simulation_csv(const std::vector<std::string>& header,
                           const std::vector<std::vector<double>>& columns);

//! The entries of a truth file's meta: block after data and model_config, in order. Each value
//! is stored as it is written.
struct TruthMeta {
  std::vector<std::pair<std::string, std::string>> entries;
  void add_number(const std::string& key, double value);           //!< "%.10g"
  void add_integer(const std::string& key, long long value);
  void add_word(const std::string& key, const std::string& text);  //!< as is, unquoted
  void add_list(const std::string& key, const std::string& items); //!< "[items]", items as is
  //! The value written for key, or "" when absent.
  std::string value(const std::string& key) const;
};

//! The truth file of a record: a comment naming it, `joint:` (io::joint_yaml of truth, as given:
//! pass the link-side totals a fit states), then `meta:` with data (the CSV's file name) and
//! model_config (the joint's config file), both quoted, and the meta entries.
std::string simulation_truth_yaml(const model::JointParams& truth, const std::string& data_name,
                                  const std::string& model_config, const TruthMeta& meta);

}  // namespace jointdyn::io
