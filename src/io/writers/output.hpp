// jointdyn/io/writers/output.hpp: writing results. Files are written whole or not at all (temp file
// in the same folder, then rename), and the outputs of one run are committed together or not at
// all (OutputSet), so a failed run leaves no half-written output and no partial set of outputs.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <memory>

#include "io/writers/output_lock.hpp"
#include "io/writers/signal_cleanup.hpp"

namespace jointdyn::io {

//! JSON with keys in insertion order (what a reader expects to see first comes first).
using Json = nlohmann::ordered_json;

//! The output files of one run, as a transaction. stage() writes each file whole to a temporary
//! file beside its destination (`<path>.tmpXXXXXX`, same folder, so the final rename is atomic);
//! commit() renames them all into place, in staging order; without commit() (an error, an early
//! return, an exception) the destructor removes the temporaries and no destination is touched;
//! SIGINT/SIGTERM/SIGHUP remove them too (io/writers/signal_cleanup.hpp). Each destination is locked
//! (OutputLock, `<path>.lock`) from stage() to commit(), so two runs writing one output set
//! cannot interleave: the second is refused as busy (InputError, exit 2).
//!   OutputSet out;
//!   out.stage(a.out, yaml);                          // InputError (exit 2) if not writable
//!   if (!draw_plot(job, a.plot, &out, &err)) return 1;  // nothing written
//!   out.commit();
//! Committed files get the usual mode (0666 & ~umask), as a plain open() would give them.
class OutputSet {
 public:
  OutputSet() = default;
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  //! Write `content` to a temporary file beside `path`. Throws InputError(path, ...) when the
  //! folder is missing or not writable, the write fails, or `path` was already staged.
  void stage(const std::string& path, const std::string& content);
  //! As stage(), with the content of the existing file `source` (e.g. a picture gnuplot drew in
  //! a private temporary folder). Throws InputError(source, ...) when it cannot be read.
  void stage_file(const std::string& path, const std::string& source);
  //! Rename every staged file to its destination. Throws InputError(path, ...) when a rename
  //! fails; the files not yet moved are then removed (the ones before it are already in place).
  void commit();
  //! Remove the staged temporaries without writing anything (what the destructor does).
  void discard();

  //! Destinations staged so far, in order.
  std::vector<std::string> paths() const;
  bool empty() const { return staged_.empty(); }

 private:
  struct Staged {
    std::string path;  //!< destination
    std::string temp;  //!< temporary file beside it
    SignalCleanup cleanup;  //!< removes temp when a signal ends the run before commit()
    std::unique_ptr<OutputLock> lock;  //!< held from stage() to commit(): another run is busy
  };
  std::vector<Staged> staged_;
};

//! Write content to path atomically (a one-file OutputSet). Throws InputError(path, ...) if the
//! folder is not writable.
void write_file_atomic(const std::string& path, const std::string& content);

//! j.dump(indent): the one way jointdyn writes JSON. Text read from files (a joint, column or
//! file name) may hold bytes that are not UTF-8, which nlohmann refuses (type_error 316); such
//! strings and keys are written with each invalid byte escaped as escape_invalid_utf8 does.
std::string dump_json(const Json& j, int indent = 2);
//! s with every byte that is not part of valid UTF-8 written as \xHH ("caf\xe9" for Latin-1
//! "caf\xe9"); valid text unchanged. For JSON, XML and CSV output of names from files.
std::string escape_invalid_utf8(const std::string& s);

//! JSON number with jointdyn's conventions: +inf -> "inf", -inf -> "-inf", NaN -> null.
Json json_number(double v);

//! A table as aligned text (first row is the header) or CSV.
std::string format_table(const std::vector<std::vector<std::string>>& rows);
std::string format_csv(const std::vector<std::vector<std::string>>& rows);

//! Fixed-point or scientific, whichever reads better, with `sig` significant digits.
std::string format_number(double v, int sig = 4);

}  // namespace jointdyn::io
