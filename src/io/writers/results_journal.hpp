// jointdyn/io/writers/results_journal.hpp: `jointdyn bench --out OUT` with a journal (issues 16, 26). A
// long run appends each dataset's row to OUT.journal, beside OUT, as soon as it finishes (header
// once, one flushed write per row), so an interrupted run keeps what it did; at the end OUT is
// replaced, atomically, by the complete results CSV (rows sorted by id) and the journal removed.
// The previous OUT stays untouched until then: a full disk or a kill mid-run leaves it whole.
// The run holds OutputLock(OUT) throughout, so a second run on OUT says it is busy.
// `--resume OUT` reads OUT.journal when there is one (the interrupted run), else OUT.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "io/writers/output_lock.hpp"
#include "io/data/suite_results.hpp"

namespace jointdyn::io {

class ResultsJournal {
 public:
  //! Lock path, then start the journal journal_path(path): the header and the `kept` rows (a
  //! resumed run's), written whole atomically, then opened for appending. InputError(path, ...)
  //! when another run holds the lock or the journal cannot be written.
  ResultsJournal(const std::string& path, const std::vector<SuiteRow>& kept);
  ~ResultsJournal();
  ResultsJournal(const ResultsJournal&) = delete;
  ResultsJournal& operator=(const ResultsJournal&) = delete;

  //! Append one row as one write and flush it to the file. Never throws (it runs from worker
  //! threads): a failed write is remembered and reported by finish().
  void append(const SuiteRow& row);
  //! Replace path by results_csv(rows), atomically, and remove the journal. InputError when an
  //! append failed (path untouched, the journal kept for --resume) or path cannot be written.
  void finish(const std::vector<SuiteRow>& rows);

 private:
  std::string path_;
  std::unique_ptr<OutputLock> lock_;
  int fd_ = -1;
  std::string error_;  //!< the first failed append
};

//! Rows of a results CSV or of an interrupted run's journal, for --resume: as read_results_csv,
//! except that a last line without a line break (the row being written when the run was killed)
//! is dropped, its dataset to be run again; *dropped_partial says whether one was.
//! Reads journal_path(path) instead when it exists (an interrupted run's journal beside its --out).
std::vector<SuiteRow> read_results_journal(const std::string& path, bool* dropped_partial = nullptr);

//! Where the journal of --out `path` is written while the run goes: path + ".journal".
std::string journal_path(const std::string& path);

}  // namespace jointdyn::io
