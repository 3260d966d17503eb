// jointdyn/io/results_journal.hpp: `jointdyn bench --out` as a journal (issue 16). A long run
// appends each dataset's row to the --out file as soon as it finishes (header once, one flushed
// write per row), so an interrupted run keeps what it did; at the end the file is replaced,
// atomically, by the complete results CSV (rows sorted by id), as a run that writes once at the
// end would leave it. This is the one output of jointdyn written before the run ends, by design:
// until the run completes, the file is a journal, not a result (`--resume FILE` reads it back).
#pragma once
#include <string>
#include <vector>

#include "io/suite_results.hpp"

namespace jointdyn::io {

class ResultsJournal {
 public:
  //! Start the journal at path: the header and the `kept` rows (a resumed run's), written whole
  //! atomically (an existing file, perhaps the --resume one, is replaced only once the new one is
  //! complete), then opened for appending. InputError(path, ...) when it cannot be written.
  ResultsJournal(const std::string& path, const std::vector<SuiteRow>& kept);
  ~ResultsJournal();
  ResultsJournal(const ResultsJournal&) = delete;
  ResultsJournal& operator=(const ResultsJournal&) = delete;

  //! Append one row as one write and flush it to the file. Never throws (it runs from worker
  //! threads): a failed write is remembered and reported by finish().
  void append(const SuiteRow& row);
  //! Replace the journal by results_csv(rows), atomically. InputError when an append failed or
  //! the file cannot be written.
  void finish(const std::vector<SuiteRow>& rows);

 private:
  std::string path_;
  int fd_ = -1;
  std::string error_;  //!< the first failed append
};

//! Rows of a results CSV or of an interrupted run's journal, for --resume: as read_results_csv,
//! except that a last line without a line break (the row being written when the run was killed)
//! is dropped, its dataset to be run again; *dropped_partial says whether one was.
std::vector<SuiteRow> read_results_journal(const std::string& path, bool* dropped_partial = nullptr);

}  // namespace jointdyn::io
