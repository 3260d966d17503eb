// fuzz/fuzz_suite.cpp: libFuzzer target for a bench suite's files: the MANIFEST.yaml reader
// (io::load_suite) and the truth-file reader (io::load_truth). The input is the manifest, with
// more files after "--- NAME" lines (fuzz_files.hpp: data CSVs, truth files, configs it names).
// Invariants of an accepted suite: datasets sorted by id, ids unique, each with data.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_files.hpp"
#include "io/data/suite.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 64 * 1024) return 0;
  static std::vector<std::string> written;
  const std::string path = jointdyn::fuzz::write_input(data, size, "MANIFEST.yaml", &written);
  try {
    const auto suite = jointdyn::io::load_suite(path);
    for (size_t i = 0; i < suite.datasets.size(); ++i) {
      if (i > 0 && !(suite.datasets[i - 1].id < suite.datasets[i].id)) std::abort();
      if (suite.datasets[i].data.empty() && suite.datasets[i].config.empty()) std::abort();
    }
  } catch (const jointdyn::InputError& e) {
    jointdyn::fuzz::expect_named(e);
  }
  for (const auto& f : written) {  // every file of the input as a truth file
    try {
      const auto t = jointdyn::io::load_truth(f);
      for (int k : t.check)
        if (k < 0 || k >= 6) std::abort();
    } catch (const jointdyn::InputError& e) {
      jointdyn::fuzz::expect_named(e);
    }
  }
  return 0;
}
