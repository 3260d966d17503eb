// fuzz/fuzz_results.cpp: libFuzzer target for bench results files, read as a baseline or --merge
// input (io::read_results_csv) and as an interrupted run's journal (io::read_results_journal).
// Invariant of an accepted file: its rows written again (io::results_csv) read back to the same
// cells, so --merge and --resume keep what they read.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_files.hpp"
#include "io/writers/results_journal.hpp"
#include "io/data/suite_results.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 64 * 1024) return 0;
  static std::vector<std::string> written;
  const std::string path = jointdyn::fuzz::write_input(data, size, "results.csv", &written);
  for (bool journal : {false, true}) {
    try {
      const auto rows = journal ? jointdyn::io::read_results_journal(path) : jointdyn::io::read_results_csv(path);
      const auto again = jointdyn::io::parse_results_csv(jointdyn::io::results_csv(rows), "again.csv");
      if (again.size() != rows.size()) std::abort();
      auto sorted = rows;
      jointdyn::io::sort_rows(&sorted);
      for (size_t i = 0; i < rows.size(); ++i)
        if (jointdyn::io::row_cells(again[i]) != jointdyn::io::row_cells(sorted[i])) std::abort();
    } catch (const jointdyn::InputError& e) {
      jointdyn::fuzz::expect_named(e);
    }
  }
  return 0;
}
