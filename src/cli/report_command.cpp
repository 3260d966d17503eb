// jointdyn/cli/report_command.cpp: `jointdyn report` - fit, margins and design of one joint in one
// self-contained HTML page (pipeline/report.hpp runs it, io/render/html_report.hpp renders it).
// Not to be confused with cli/report.hpp (the margins command's table/JSON helpers).
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "io/writers/output_lock.hpp"
#include "io/text/text.hpp"
#include "pipeline/report.hpp"
#include "pipeline/report_arm.hpp"

// JOINTDYN_VERSION is the project's VERSION, unquoted (src/CMakeLists.txt): a quoted string on
// the command line would not survive the layering check's re-compilation.
#ifndef JOINTDYN_VERSION
#define JOINTDYN_VERSION unknown
#endif
#define JOINTDYN_STR2(x) #x
#define JOINTDYN_STR(x) JOINTDYN_STR2(x)

namespace jointdyn::cli {
namespace {

struct ReportArgs {
  std::string config;
  std::vector<std::string> data;
  std::string out;
  std::string preset;
  std::vector<std::string> vary;
  std::vector<std::string> set;
  std::vector<std::string> moves;
  std::string trajectory;
  std::string objective, feedforward;
  pipeline::RateArgs rate;
  bool quiet = false;
  Format format = Format::Table;
};

//! The command as parsed (quoted where needed), for the page's header.
std::string command_line(const ReportArgs& a) {
  auto q = [](const std::string& s) {
    return s.find_first_of(" \t'\"$") == std::string::npos ? s : "'" + s + "'";
  };
  std::string t = "jointdyn report";
  if (!a.config.empty()) t += " " + q(a.config);
  for (const auto& d : a.data) t += " --data " + q(d);
  if (!a.preset.empty()) t += " --preset " + a.preset;
  for (const auto& v : a.vary) t += " --vary " + q(v);
  if (!a.objective.empty()) t += " --objective " + a.objective;
  if (a.rate.rate_hz >= 0.0) t += " --rate " + io::format_double(a.rate.rate_hz);
  if (a.rate.computation_delay) t += " --computation-delay";
  for (const auto& s : a.set) t += " --set " + q(s);
  for (const auto& m : a.moves) t += " --move " + q(m);
  if (!a.trajectory.empty()) t += " --trajectory " + q(a.trajectory);
  if (!a.feedforward.empty()) t += " --feedforward " + a.feedforward;
  return t + " --out " + q(a.out);
}

//! Now in UTC, or SOURCE_DATE_EPOCH's time when set (reproducible pages).
std::string date_utc() {
  std::time_t t = std::time(nullptr);
  if (const char* e = std::getenv("SOURCE_DATE_EPOCH")) t = static_cast<std::time_t>(std::strtoll(e, nullptr, 10));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[40];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return b;
}

int run_report(const ReportArgs& a) {
  pipeline::ReportRequest q;
  q.config = a.config;
  q.data = a.data;
  if (!q.config.empty() && looks_like_record(q.config)) {  // `jointdyn report RECORD.csv`, as fit takes it
    q.data.insert(q.data.begin(), q.config);
    q.config.clear();
  }
  q.preset = a.preset;
  q.vary = a.vary;
  q.set = a.set;
  q.moves = a.moves;
  q.trajectory = a.trajectory;
  q.objective = a.objective;
  q.feedforward = a.feedforward;
  q.rate = a.rate;
  q.command_line = command_line(a);
  q.date_utc = date_utc();
  q.version = std::string("jointdyn ") + JOINTDYN_STR(JOINTDYN_VERSION);
  io::check_output_path(a.out);  // before the fit and the design, not after them
  if (pipeline::is_arm_report_request(q)) {  // a rigid-body arm config with logs: its identification
    for (const auto& [flag, given] : {std::pair<const char*, bool>{"--objective", !q.objective.empty()},
                                      {"--feedforward", !q.feedforward.empty()},
                                      {"--rate", q.rate.rate_hz >= 0.0 || q.rate.computation_delay}})
      if (given)
        throw InputError(flag, "an arm identification page has no design (run `jointdyn design` on the identified arm)");
    const pipeline::ArmReportRun run = pipeline::run_arm_report(q);
    io::OutputSet outputs;
    outputs.stage(a.out, run.html);
    outputs.commit();
    if (a.format == Format::Json) {
      std::cout << io::dump_json(pipeline::arm_report_json(run, a.out)) << "\n";
      return run.exit_code();
    }
    std::string line = "report: wrote " + a.out;
    for (const auto& v : run.page.verdicts) line += "; " + v.title + " " + v.answer;
    std::cout << line << "\n";
    return run.exit_code();
  }
  const pipeline::ReportRun run = pipeline::run_report(q, [&](const std::string& n) {
    if (!a.quiet) std::cerr << n << "\n";
  });
  io::OutputSet outputs;
  outputs.stage(a.out, run.html);
  outputs.commit();
  if (a.format == Format::Json) {
    std::cout << io::dump_json(pipeline::report_json(run, a.out)) << "\n";
    return run.exit_code();
  }
  std::string line = "report: wrote " + a.out;
  for (const auto& v : run.page.verdicts) line += "; " + v.title + " " + v.answer;
  std::cout << line << "\n";
  return run.exit_code();
}

void add_report_command(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand("report", "One self-contained HTML page: a joint's fit, margins and design, or an arm's identification");
  sub->footer(
      "Fit a voltage-driven joint to recorded data (as `jointdyn fit`), compute the fitted loop's exact margins\n"
      "(as `jointdyn margins`) and search its design (as `jointdyn design`: vary B in [1e-5, 10] with n fixed,\n"
      "preset classic, unless --preset/--vary say otherwise), then write one HTML page: the verdicts first\n"
      "(identifiable? margins met? recommended design) with the key numbers, what was run, data vs model and\n"
      "residuals per channel, parameters with sigma, the correlation matrix, warnings, the Bode plot with GM\n"
      "marked at the phase crossover and PM at the gain crossover, the design map with the feasible region\n"
      "and the optimum, and the constraint table. Charts are inline SVG; the page has no script and no\n"
      "external reference (it opens offline and prints on A4). Without data, a joint or arm config (such as\n"
      "configs/paper_arm.yaml) gives the joints and the page holds margins and design per joint only.\n"
      "A rigid-body arm config (arm.urdf or arm.dh) with --data LOG.csv: the page of its identification, as\n"
      "`jointdyn fit ARM_CONFIG` runs it (identifiable? predicts the log? physically consistent?), per joint the\n"
      "measured and predicted torque and the residual, the base parameters with sigma and identifiability, the\n"
      "combinations a poor log determines, the consistent set; exit 1 when some base parameter is not identifiable.\n"
      "With a task and drive data, a varied n is searched inside each joint's gear range for the task, as `jointdyn\n"
      "design` does (same settings: --objective, --rate, --computation-delay, --feedforward).\n"
      "Exit 0 when the page is written (verdicts are on the page), 1 when the fit failed or did not converge,\n"
      "or a task's design (--move/--trajectory) is not certified (the page is still written and says so, with\n"
      "each joint's speed-torque plane), 2 on bad input.\n"
      "Examples:\n"
      "  jointdyn report --data datasets/paper_joint1_step.csv --out report.html\n"
      "  jointdyn report --data datasets/paper_joint1_prbs.csv --vary B=1e-5:10 --vary n=1:100 --out report.html\n"
      "  jointdyn report configs/design_arm.yaml --out arm_report.html\n"
      "  jointdyn report configs/puma560.yaml --out puma_report.html --format json   # a rigid-body arm config\n"
      "  jointdyn report configs/puma560_re40.yaml --move joint2=1:1 --out drive.html   # exit 1: the P loop's 1.5 % sag is not certified\n"
      "  jointdyn report configs/puma560_re40_pid.yaml --vary n=1:500 --vary Kp=10:1000 --vary Kd=0.01:10 --vary Ki=1:1000 --objective crossover --rate 1000 --move joint2=1:1 --feedforward gravity+task --out pid.html\n"
      "  jointdyn report configs/puma560.yaml --set joint2.gear_ratio=80 --out puma_n80.html   # per joint the worst margins over the workspace too\n"
      "  jointdyn arm configs/puma560.yaml --simulate --step joint2=0.5 --step joint3=-0.5 --duration 4 --loop-gain 250 --sample-rate 1000 --out sim.csv\n"
      "  jointdyn report configs/puma560.yaml --data sim.csv --out arm_fit.html  # exit 1");
  sub->add_option("config,--config", a->config,
                  "Fit config (data:/identify: sections), a record CSV (as --data takes it), or a joint/arm config for "
                  "margins and design only")
      ->check(kExistingFile);
  sub->add_option("--data", a->data, "Measurement CSV (repeatable: records are fitted jointly)")->check(kExistingFile);
  sub->add_option("--out", a->out, "The HTML page to write (written whole or not at all)")->required();
  sub->add_option("--preset", a->preset, "Design constraint preset: classic (default) or paper");
  sub->add_option("--vary", a->vary, "Design variable NAME=LO:HI or NAME=V1,V2,... (repeatable) in the field's SI unit, as `jointdyn design "
                  "--vary`, e.g. --vary B=1e-5:10 --vary n=1:100");
  sub->add_option("--set", a->set,
                  "A joint or arm config (no --data): set a joint key, KEY=VALUE on every joint or JOINT.KEY=VALUE on "
                  "one, as `jointdyn design --set` (repeatable), e.g. --set joint2.gear_ratio=80");
  sub->add_option("--move", a->moves,
                  "Rigid-body arm with drive data: a task move JOINT=DELTA_RAD:DURATION_S (repeatable, as `jointdyn "
                  "design --move`): the design simulated over it, per joint its speed-torque plane and current, "
                  "e.g. --move joint2=1:1");
  sub->add_option("--trajectory", a->trajectory, "Rigid-body arm: the task as a CSV (time_s, <joint>_position_rad)")
      ->check(kExistingFile);
  sub->add_option("--objective", a->objective,
                  "Design objective, as `jointdyn design`: peak:paper, peak:kv, peak:band, crossover or bandwidth");
  add_rate_options(sub, &a->rate);
  sub->add_option("--feedforward", a->feedforward,
                  "With --move/--trajectory: the feed-forward of the task's run, none (default), gravity or "
                  "gravity+task, as `jointdyn design --feedforward`");
  sub->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}};
  sub->add_option("--format", a->format,
                  "What stdout says: table (default: one line, the page's verdicts) or json (verdicts, warnings and "
                  "per joint the margins and design; the page is written either way)")
      ->transform(choice_of(fmts));
  sub->callback([a, exit_code]() { *exit_code = run_report(*a); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(65, add_report_command);
}  // namespace jointdyn::cli
