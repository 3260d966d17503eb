// jointdyn/io/writers/results_journal.cpp
#include "io/writers/results_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"
#include "io/data/input_file.hpp"
#include "io/writers/output.hpp"

namespace jointdyn::io {
namespace {

//! The CSV line of one row (results_csv of one row, without its header).
std::string row_line(const SuiteRow& row) {
  const std::string csv = results_csv({row});
  return csv.substr(csv.find('\n') + 1);
}

}  // namespace

std::string journal_path(const std::string& path) { return path + ".journal"; }

ResultsJournal::ResultsJournal(const std::string& path, const std::vector<SuiteRow>& kept) : path_(path) {
  check_output_path(path);
  lock_ = std::make_unique<OutputLock>(path);
  const std::string journal = journal_path(path);
  write_file_atomic(journal, results_csv(kept));
  fd_ = ::open(journal.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw InputError(journal, std::string("cannot append to the results journal: ") + std::strerror(errno));
}

ResultsJournal::~ResultsJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsJournal::append(const SuiteRow& row) {
  if (fd_ < 0 || !error_.empty()) return;
  const std::string line = row_line(row);
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = std::string("writing the row of '") + row.id + "' failed: " + std::strerror(errno);
      return;
    }
    done += static_cast<size_t>(n);
  }
  ::fdatasync(fd_);
}

void ResultsJournal::finish(const std::vector<SuiteRow>& rows) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!error_.empty())
    throw InputError(path_, error_ + "; " + path_ + " is unchanged, the rows done are in " + journal_path(path_) +
                                " (--resume " + path_ + " continues)");
  write_file_atomic(path_, results_csv(rows));
  ::unlink(journal_path(path_).c_str());
  lock_.reset();
}

std::vector<SuiteRow> read_results_journal(const std::string& path, bool* dropped_partial) {
  struct stat st {};
  const std::string journal = journal_path(path);
  const std::string& file = ::stat(journal.c_str(), &st) == 0 ? journal : path;
  std::string text = read_input_file(file, "results file", max_csv_bytes(), "JOINTDYN_MAX_CSV_BYTES");
  bool dropped = false;
  if (!text.empty() && text.back() != '\n') {
    const size_t nl = text.rfind('\n');
    // Only a data row is dropped: a file that is all header (no line break at all) stays an error.
    if (nl != std::string::npos) {
      text.erase(nl + 1);
      dropped = true;
    }
  }
  if (dropped_partial) *dropped_partial = dropped;
  return parse_results_csv(text, file);
}

}  // namespace jointdyn::io
