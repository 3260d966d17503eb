// jointdyn/io/render/plot.hpp: the one place jointdyn runs gnuplot. Each drawing happens in a private
// temporary folder (mkdtemp under $TMPDIR, else /tmp; mode 0700) that holds the script, the data
// files, gnuplot's messages and the picture, and is removed afterwards; no fixed path is used.
// The picture is staged into an OutputSet, so it reaches its destination only together with the
// run's other outputs (io/writers/output.hpp).
//
// The program run is `gnuplot`, or the one named by the environment variable JOINTDYN_GNUPLOT
// (a path or a name looked up in PATH; tests point it at `false` or at a fake gnuplot). It runs
// in its own process group and is killed with it after JOINTDYN_GNUPLOT_TIMEOUT seconds (default
// 30); on SIGINT/SIGTERM/SIGHUP the group is killed and the temporary files removed.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "io/writers/output.hpp"
#include "io/writers/signal_cleanup.hpp"

namespace jointdyn::io {

//! A private temporary folder: created by mkdtemp (mode 0700) under $TMPDIR (or /tmp when it is
//! unset or empty) with the name `<prefix>-XXXXXX`, and removed with everything in it when the
//! object goes out of scope. Throws InputError when it cannot be created.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "jointdyn");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  //! path() + "/" + name.
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  //! file(name), registered for removal when a signal ends the run (io/writers/signal_cleanup.hpp).
  std::string track(const std::string& name);

 private:
  std::string path_;
  std::vector<SignalCleanup> cleanup_;  //!< the folder (removed last on a signal) and tracked files
};

//! The terminal jointdyn's SVG plots use unless a job says otherwise.
inline constexpr const char* kSvgTerminal = "svg size 900,640 dynamic noenhanced font 'Helvetica,12'";

//! What to draw. The script runs with the private folder as working directory: it names its data
//! files by their bare names (e.g. `plot 'bode.csv' using 1:2`). draw_plot() puts
//! `set terminal <terminal>` and `set output '<picture>'` before it and `unset output` after it.
struct PlotJob {
  std::string script;  //!< gnuplot commands (no `set output`)
  std::vector<std::pair<std::string, std::string>> data;  //!< (bare file name, content) written first
  std::string terminal = kSvgTerminal;  //!< gnuplot terminal line, e.g. "pngcairo size 900,420"
  int panels = 1;  //!< stacked panels (the height of a text plot, *.txt)
};

//! The terminal a picture at dest is drawn with: a *.txt destination is a text plot (gnuplot's dumb
//! terminal, 100 columns, 26 lines per panel: for a terminal, a CI log or a README), anything else
//! job.terminal (SVG, or PNG when the job asks for it).
std::string terminal_for(const PlotJob& job, const std::string& dest);
//! The script a text plot runs: the key below each panel, each y-axis label over its panel's top
//! left corner (the dumb terminal draws no y label).
std::string text_plot_script(const std::string& script);

//! The time limit of one drawing: $JOINTDYN_GNUPLOT_TIMEOUT seconds when a number > 0, else 30.
double gnuplot_timeout_s();
//! The program draw_plot() runs: $JOINTDYN_GNUPLOT when set and non-empty, else "gnuplot".
std::string gnuplot_program();

//! Run gnuplot on `job` in a private TempDir and stage the picture it drew as `dest` in `outputs`
//! (nothing reaches `dest` before outputs->commit()). The temp folder is gone when this returns.
//! Returns false with *error set when gnuplot is missing, fails (its messages are quoted), or draws
//! nothing. Throws InputError (from OutputSet::stage_file) when `dest`'s folder is not writable.
bool draw_plot(const PlotJob& job, const std::string& dest, OutputSet* outputs, std::string* error);

}  // namespace jointdyn::io
