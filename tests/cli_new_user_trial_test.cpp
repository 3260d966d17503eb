// tests/cli_new_user_trial_test.cpp: gaps a new user met in the CLI, each pinned down: one message
// for a mistyped command or flag; bode's frequency flags (rad/s) against its Hz column; sweep's
// swept CSV column naming its unit; `not settled` instead of `inf` in arm step tables (null and
// "settled": false in JSON); a missing record CSV called RECORD; the arm config's warnings in JSON;
// CSV columns in other units (time_ms) and records without voltage told how to declare them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using nlohmann::json;

std::string format_ms(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// A mistype gets its did-you-mean and nothing else: not CLI11's "A subcommand is required" or
// "The following arguments were not expected" after it.
TEST(CliTypoMessage, OneMessageAndExitTwo) {
  struct Case {
    const char* args;
    const char* hint;
  };
  for (const Case& c : {Case{"margns configs/paper_joint1.yaml", "unknown command 'margns' (did you mean 'margins'?)"},
                        Case{"margins configs/paper_joint1.yaml --fromat json",
                             "unknown option '--fromat' for `jointdyn margins` (did you mean '--format'?)"},
                        Case{"margins configs/paper_joint1.yaml --fromat=json", "(did you mean '--format'?)"},
                        Case{"bode configs/paper_joint1.yaml --frequncies 1,10", "(did you mean '--frequencies'?)"}}) {
    const RunResult r = run_jointdyn(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.hint), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "error: "), 1u) << r.err;
    EXPECT_EQ(r.err.find("not expected"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("subcommand is required"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--help` for more information"), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "\n"), 2u) << "the hint and where to read more:\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // Without a suggestion to make, CLI11's own message stays (a stray positional, a short flag).
  const RunResult extra = run_jointdyn("margins configs/paper_joint1.yaml configs/paper_joint2.yaml");
  EXPECT_EQ(extra.exit_code, 2);
  EXPECT_NE(extra.err.find("not expected: configs/paper_joint2.yaml"), std::string::npos) << extra.err;
}

// Without a positional CONFIG, CLI11 takes the mistyped flag's value for CONFIG ("CONFIG: no such
// file: json"): the unknown flag is reported instead, as when CONFIG is given.
TEST(CliTypoMessage, UnknownFlagWithoutConfigIsNotTakenForConfig) {
  struct Case {
    const char* args;
    const char* hint;
  };
  for (const Case& c :
       {Case{"fit --data datasets/paper_joint1_step.csv --fromat json",
             "unknown option '--fromat' for `jointdyn fit` (did you mean '--format'?)"},
        Case{"margins --num 1 --den '1 1 0' --fromat json",
             "unknown option '--fromat' for `jointdyn margins` (did you mean '--format'?)"},
        Case{"bode --num 1 --den '1 1 0' --unts Hz", "unknown option '--unts' for `jointdyn bode` (did you mean '--units'?)"},
        Case{"design --model x.yaml --fromat json", "unknown option '--fromat' for `jointdyn design`"}}) {
    const RunResult r = run_jointdyn(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.hint), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("no such file"), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "error: "), 1u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // A real missing CONFIG is still named as such.
  const RunResult missing = run_jointdyn("margins no_such_config.yaml --format json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("error: CONFIG: no such file: no_such_config.yaml"), std::string::npos) << missing.err;
}

// A flag hint only for a near miss, as for commands: '--xyz' is 3 edits from '--out' (no hint);
// '--fromat' and '--unts' are near '--format' and '--units'.
TEST(CliTypoMessage, FlagHintsOnlyForANearMiss) {
  const RunResult far = run_jointdyn("margins configs/paper_joint1.yaml --xyz 3");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("error: unknown option '--xyz' for `jointdyn margins`\n"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  for (const auto& [typed, meant] : {std::pair<std::string, std::string>{"--fromat json", "--format"},
                                     {"--unts Hz", "--units"}}) {
    const RunResult near = run_jointdyn("margins configs/paper_joint1.yaml " + typed);
    EXPECT_EQ(near.exit_code, 2);
    EXPECT_NE(near.err.find("(did you mean '" + meant + "'?)"), std::string::npos) << near.err;
  }
}

// The motor terms and the input delay are time-record terms: asked of a frequency-response record
// they are an input error (exit 2, naming the flags) before any fitting, not a "numerical_failure"
// summary with exit 1 and an empty table.
TEST(CliFitFrequencyRecord, MotorTermsAndDelayAreRefusedAsInput) {
  for (const char* flag : {"--coulomb", "--voltage-offset", "--estimate-delay 2", "--input-delay 1"}) {
    const RunResult r = run_jointdyn(std::string("fit --data datasets/heavy_frf.csv --format json ") + flag);
    EXPECT_EQ(r.exit_code, 2) << flag << "\n" << r.out;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find("apply to time records only, not to frequency-response records"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(std::string(flag).substr(0, std::string(flag).find(' '))), std::string::npos) << r.err;
  }
  const RunResult plain = run_jointdyn("fit --data datasets/heavy_frf.csv --format json");
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
}

// Every parse error is one `error:` line and a pointer at --help: no command, `help COMMAND` (which
// CLI11 ran into the command's own errors), a stray argument; a did-you-mean only for a near miss.
TEST(CliTypoMessage, CommandErrorsSayErrorAndPointAtHelp) {
  struct Case {
    const char* args;
    const char* says;
    const char* help;
  };
  for (const Case& c : {Case{"", "error: no command given; commands: margins, ", "`jointdyn --help`"},
                        Case{"help margins", "error: `jointdyn help` is not a command", "`jointdyn margins --help`"},
                        Case{"margins configs/paper_joint1.yaml extra", "error: The following argument was not expected: extra",
                             "`jointdyn margins --help`"},
                        Case{"xyz", "error: unknown command 'xyz'; commands: ", "`jointdyn --help`"},
                        // CLI11 takes the later word for the command: the pointer is not at it.
                        Case{"xyz margins", "error: unknown command 'xyz'; commands: ", "`jointdyn --help`"},
                        Case{"bod configs/paper_joint1.yaml", "error: unknown command 'bod' (did you mean 'bode'?)",
                             "`jointdyn --help`"}}) {
    const RunResult r = run_jointdyn(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err.rfind(c.says, 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("Run " + std::string(c.help) + " for more information."), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "\n"), 2u) << r.err;
    EXPECT_EQ(r.err.find("did you mean 'arm'"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

// A column whose name carries another unit (time_ms, position_deg, current_mA) is not hinted to the
// SI name (renaming time_ms to time_s reads ms as s): the message quotes the config line declaring
// the unit, and that line, put in a config, fits the record to the paper's joint 1.
TEST(CliCsvColumnHint, UnitSuffixQuotesTheUnitsConfigLine) {
  std::ifstream in(source_dir() + "/datasets/paper_joint1_step.csv");
  std::string line, csv;
  std::getline(in, line);
  ASSERT_EQ(line, "time_s,voltage_V,position_rad,current_A");
  csv = "time_ms,voltage_V,position_rad,current_A\n";
  while (std::getline(in, line)) {
    const size_t comma = line.find(',');
    csv += format_ms(std::stod(line.substr(0, comma)) * 1000.0) + line.substr(comma) + "\n";
  }
  const std::string rec = write_temp("step_ms.csv", csv);
  const RunResult bare = run_jointdyn("fit --data '" + rec + "'");
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_NE(bare.err.find("unknown column 'time_ms'"), std::string::npos) << bare.err;
  EXPECT_EQ(bare.err.find("did you mean"), std::string::npos) << bare.err;
  const std::string yaml = "data: {columns: {time: time_ms}, units: {time: ms}}";
  ASSERT_NE(bare.err.find("`" + yaml + "`"), std::string::npos) << bare.err;
  const RunResult fit = run_jointdyn("fit '" + write_temp("ms.yaml", yaml + "\n") + "' --data '" + rec + "' --format json");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const json p = json::parse(fit.out)["parameters"];
  EXPECT_NEAR(p["J"]["value"].get<double>(), 0.001, 1e-5);  // truth: datasets/README.md
  EXPECT_NEAR(p["R"]["value"].get<double>(), 2.5, 0.025);
  EXPECT_NEAR(p["L"]["value"].get<double>(), 0.004, 4e-5);
  for (const char* c : {"position_deg", "current_mA"}) {
    const std::string ch = std::string(c).substr(0, std::string(c).find('_'));
    const std::string unit = std::string(c).substr(ch.size() + 1);
    const std::string head = std::string("time_s,voltage_V,") + c + "\n";
    const RunResult r = run_jointdyn("fit --data '" + write_temp("u.csv", head + "0,0,0\n1,1,1\n2,1,2\n") + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("`data: {columns: {" + ch + ": " + c + "}, units: {" + ch + ": " + unit + "}}`"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
  }
}

// A record in ms (or mA) under the SI header trips the plausibility warnings; each quotes the config
// line declaring the unit, and that line, put in a config, fits the record to the paper's joint 1.
TEST(CliCsvColumnHint, UnitWarningsQuoteAWorkingConfigLine) {
  struct Case {
    double time_scale, current_scale;
    const char* yaml;
  };
  for (const Case& c : {Case{1000.0, 1.0, "data: {units: {time: ms}}"}, Case{1.0, 1000.0, "data: {units: {current: mA}}"}}) {
    std::ifstream in(source_dir() + "/datasets/paper_joint1_step.csv");
    std::string line, csv;
    std::getline(in, line);
    csv = line + "\n";
    while (std::getline(in, line)) {
      const size_t a = line.find(','), b = line.rfind(',');
      csv += format_ms(std::stod(line.substr(0, a)) * c.time_scale) + line.substr(a, b - a) + "," +
             format_ms(std::stod(line.substr(b + 1)) * c.current_scale) + "\n";
    }
    const std::string rec = write_temp("scaled.csv", csv);
    const RunResult warned = run_jointdyn("fit --data '" + rec + "' --format json");
    ASSERT_EQ(warned.exit_code, 0) << warned.err;
    const std::string quoted = std::string("say so in a config: `") + c.yaml + "`";
    EXPECT_NE(json::parse(warned.out)["warnings"].dump().find(quoted), std::string::npos) << warned.out;
    const RunResult fit = run_jointdyn("fit '" + write_temp("u.yaml", std::string(c.yaml) + "\n") + "' --data '" + rec +
                                       "' --format json");
    ASSERT_EQ(fit.exit_code, 0) << fit.err;
    const json j = json::parse(fit.out);
    EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump();
    EXPECT_NEAR(j["parameters"]["J"]["value"].get<double>(), 0.001, 1e-5) << c.yaml;  // datasets/README.md
    EXPECT_NEAR(j["parameters"]["R"]["value"].get<double>(), 2.5, 0.025) << c.yaml;
  }
}

// A record with no voltage column (a force- or current-driven rig such as EMPS) is fitted through an
// experiment: config: the message says so and names configs/emps.yaml, which is such a config.
TEST(CliCsvColumnHint, NoVoltageColumnPointsAtTheExperimentConfig) {
  ASSERT_NE(slurp(source_dir() + "/configs/emps.yaml").find("\nexperiment:\n"), std::string::npos);
  const std::string emps = "t_s,qm_m,qg_m,vir_V\n0,0,0,0\n0.001,0,0,1\n0.002,0,0,1\n";
  const std::string no_v = "time_s,position_rad\n0,0\n1,1\n2,2\n";
  for (const std::string& text : {emps, no_v}) {
    const RunResult r = run_jointdyn("fit '" + write_temp("r.csv", text) + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("needs an `experiment:` config, see configs/emps.yaml"), std::string::npos) << r.err;
  }
  // With a voltage column, an unknown column is not sent to experiment configs.
  const RunResult v = run_jointdyn("fit '" + write_temp("v.csv", "time_s,voltage_V,pos\n0,0,0\n1,1,1\n2,1,2\n") + "'");
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find("unknown column 'pos'"), std::string::npos) << v.err;
  EXPECT_EQ(v.err.find("experiment:"), std::string::npos) << v.err;
}

// --w-min/--w-max/--frequencies take rad/s with or without --units Hz; the Hz table's column is
// f Hz = w / (2 pi) (not "w Hz"), and --help says which unit each flag takes.
TEST(CliBodeUnits, GridFlagsAreRadPerSecondAndTheHzColumnIsF) {
  const RunResult hz = run_jointdyn("bode configs/paper_joint1.yaml --w-min 6.283185307179586 --w-max 628.3185307179586 "
                                    "--points 3 --units Hz");
  ASSERT_EQ(hz.exit_code, 0) << hz.err;
  std::istringstream in(hz.out);
  std::string header, rule, row;
  std::getline(in, header);
  std::getline(in, rule);
  EXPECT_EQ(header.rfind("joint  f Hz ", 0), 0u) << header;
  EXPECT_EQ(header.find("w Hz"), std::string::npos) << header;
  for (double f_expected : {1.0, 10.0, 100.0}) {  // 2 pi, 20 pi, 200 pi rad/s, log-spaced
    ASSERT_TRUE(std::getline(in, row)) << hz.out;
    std::istringstream cells(row);
    std::string joint;
    double f = 0;
    cells >> joint >> f;
    EXPECT_NEAR(f, f_expected, 1e-12 * f_expected) << row;
  }
  const RunResult si = run_jointdyn("bode configs/paper_joint1.yaml --frequencies 1 --units rad/s");
  ASSERT_EQ(si.exit_code, 0) << si.err;
  EXPECT_EQ(si.out.rfind("joint  w rad/s", 0), 0u) << si.out;
  const RunResult h = run_jointdyn("bode --help");
  ASSERT_EQ(h.exit_code, 0);
  for (const char* flag : {"--w-min", "--w-max", "--frequencies"}) {
    const size_t at = h.out.find(std::string("  ") + flag);
    ASSERT_NE(at, std::string::npos) << flag;
    const std::string line = h.out.substr(at, h.out.find("\n  -", at + 3) - at);
    EXPECT_NE(line.find("rad/s, also with --units Hz"), std::string::npos) << line;
  }
  EXPECT_NE(h.out.find("'f Hz' = w / (2 pi)"), std::string::npos) << h.out;
}

// The swept column names its unit like the others do (w_rad_s, pm_deg), by the joint field table.
TEST(CliSweepCsvHeader, SweptColumnNamesItsUnit) {
  struct Case {
    const char* param;
    const char* values;
    const char* column;
  };
  for (const Case& c : {Case{"B", "0.001,0.01", "B_Nms_per_rad"}, Case{"damping_Nms_per_rad", "0.001", "B_Nms_per_rad"},
                        Case{"J", "0.002", "J_kg_m2"}, Case{"Kp", "2", "Kp_V_per_rad"}, Case{"n", "2", "n"}}) {
    const RunResult r = run_jointdyn(std::string("sweep configs/paper_joint1.yaml --param ") + c.param + " --values " +
                                     c.values + " --format csv");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
              std::string("joint,") + c.column + ",gm,gm_db,pm_deg,peak_db,wg_rad_s,wp_rad_s,stable,paper_rule,engineering")
        << c.param;
  }
  const RunResult h = run_jointdyn("sweep --help");
  EXPECT_NE(h.out.find("B_Nms_per_rad"), std::string::npos) << h.out;
}

// A 0.5 rad step of the PUMA's shoulder at Kp = 250 V/rad has not settled after 0.2 s: the table says
// so instead of `inf`; JSON has settling_s null with "settled": false (no "inf" string); a run long
// enough to settle reports the time and "settled": true; a joint not stepped has both null.
TEST(CliArmSettling, NotSettledIsSaidInTheTableAndNullInJson) {
  const std::string base = "arm configs/puma560.yaml --simulate --step joint2=0.5 --loop-gain 250 --duration ";
  const RunResult t = run_jointdyn(base + "0.2");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.out.find("inf"), std::string::npos) << t.out;
  EXPECT_EQ(count_of(t.out, "not settled within 0.2 s  "), 2u) << "coupled and independent:\n" << t.out;
  EXPECT_NE(t.out.find("(--duration)"), std::string::npos) << t.out;
  const RunResult j = run_jointdyn(base + "0.2 --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(j.out.find("\"inf\""), std::string::npos) << j.out;
  const json js = json::parse(j.out);
  for (const char* run : {"coupled", "independent"}) {
    const json& f = js["joints"][1][run];
    EXPECT_TRUE(f["settling_s"].is_null()) << f.dump();
    EXPECT_EQ(f["settled"], false) << f.dump();
    EXPECT_NEAR(f["max_error_rad"].get<double>(), 0.5, 1e-9) << "still short of the band: the step itself";
    EXPECT_TRUE(js["joints"][0][run]["settled"].is_null()) << "not stepped";
  }
  const RunResult l = run_jointdyn(base + "2 --format json");
  ASSERT_EQ(l.exit_code, 0) << l.err;
  const json ls = json::parse(l.out);
  for (const char* run : {"coupled", "independent"}) {
    const json& f = ls["joints"][1][run];
    ASSERT_TRUE(f["settling_s"].is_number()) << f.dump();
    EXPECT_GT(f["settling_s"].get<double>(), 0.2) << "it had not settled by 0.2 s";
    EXPECT_LT(f["settling_s"].get<double>(), 2.0);
    EXPECT_EQ(f["settled"], true) << f.dump();
  }
  const RunResult lt = run_jointdyn(base + "2");
  EXPECT_EQ(lt.out.find("not settled"), std::string::npos) << lt.out;
}

// fit's positional takes a config or a record: a missing *.csv is a missing RECORD, a missing
// *.yaml a missing CONFIG; both exit 2 and write nothing.
TEST(CliFitRecordArg, MissingCsvIsCalledRecord) {
  RunResult r = run_jointdyn("fit nosuch.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: RECORD: no such file: nosuch.csv"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("CONFIG"), std::string::npos) << r.err;
  r = run_jointdyn("fit nosuch.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: CONFIG: no such file: nosuch.yaml"), std::string::npos) << r.err;
  r = run_jointdyn("fit datasets");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("datasets is a folder, not a file"), std::string::npos) << r.err;
  r = run_jointdyn("fit datasets/paper_joint1_step.csv --format json");  // an existing record still fits
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The PUMA's two non-physical link inertias are warned about on stderr and listed in the JSON
// `warnings` of every arm mode (once each), a --q outside a range after them.
TEST(CliArmWarningsJson, ConfigWarningsAreInEveryModesJson) {
  for (const char* mode : {"--q 0,0.5,-1", "--workspace --grid 9", "--simulate --duration 0.05"}) {
    const RunResult r = run_jointdyn(std::string("arm configs/puma560.yaml --format json ") + mode);
    ASSERT_EQ(r.exit_code, 0) << mode << "\n" << r.err;
    const json w = json::parse(r.out)["warnings"];
    ASSERT_EQ(w.size(), 2u) << mode << ": " << w.dump();
    EXPECT_NE(w[0].get<std::string>().find("puma560.yaml:23:55: link 'link1'"), std::string::npos) << w.dump();
    EXPECT_NE(w[1].get<std::string>().find("link 'link3'"), std::string::npos) << w.dump();
    EXPECT_NE(w[1].get<std::string>().find("triangle inequality"), std::string::npos) << w.dump();
    EXPECT_EQ(count_of(r.err, "warning: "), 2u) << mode << ": printed once each\n" << r.err;
    EXPECT_NE(r.err.find("warning: " + w[1].get<std::string>()), std::string::npos) << r.err;
  }
  for (const char* mode : {"--q 0,5,-1", "--simulate --q 0,5,0 --duration 0.05"}) {
    const RunResult r = run_jointdyn(std::string("arm configs/puma560.yaml --format json ") + mode);
    ASSERT_EQ(r.exit_code, 0) << mode << "\n" << r.err;
    const json w = json::parse(r.out)["warnings"];
    ASSERT_GE(w.size(), 3u) << w.dump();
    EXPECT_EQ(w[2], "q[2] = 5 rad is outside the range [-1.91986, 1.91986] of joint 'joint2'") << w.dump();
    EXPECT_EQ(count_of(r.err, "q[2] = 5 rad is outside"), 1u) << r.err;
  }
  const json dh = json::parse(run_jointdyn("arm configs/paper_arm_dh.yaml --q 0,0.3,0.5 --format json").out);
  EXPECT_TRUE(dh["warnings"].is_array() && dh["warnings"].empty()) << dh["warnings"].dump();
}

}  // namespace
}  // namespace jointdyn::test
