// tests/cli_inputs_bounded_test.cpp: the binary on inputs a user or a disk can produce (issue 26):
// devices and folders named for files, names that are not UTF-8, one record given twice, suite
// folders with unreadable entries, non-finite baselines and thresholds, a busy or unwritable
// output, a --resume after a dataset changed, and simulate requests beyond a double or a record.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_util.hpp"
#include "io/data/suite_results.hpp"
#include "suite_util.hpp"

namespace jointdyn::test {
namespace {

namespace fs = std::filesystem;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

SyntheticDataset tiny(const std::string& id, unsigned seed) {
  SyntheticDataset d;
  d.id = id;
  d.joint = joint_of(0.001 + 0.0001 * seed, 0.001 + 0.0002 * seed);
  d.duration_s = 0.5;
  d.seed = seed;
  return d;
}

TEST(CliInputsBounded, DevicesAndFoldersAreNamedNotReadForever) {
  auto r = run_jointdyn("fit --data /dev/zero");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "/dev/zero: data file is a device, not a regular file")) << r.err;
  r = run_jointdyn("fit /dev/zero");  // as the positional CONFIG-or-RECORD
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "/dev/zero: config file is a device, not a regular file")) << r.err;
  r = run_jointdyn("margins /dev/zero");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "is a device, not a regular file")) << r.err;
  const std::string d = temp_dir();
  const std::string cfg = d + "/arm.yaml";
  fs::create_directory(d + "/folder.urdf");
  std::ofstream(cfg) << "arm:\n  urdf: folder.urdf\n  base_link: a\n  tip_link: b\n";
  r = run_jointdyn("arm " + cfg + " --q 0");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "'arm.urdf' = \"folder.urdf\": is a directory, not a file")) << r.err;
}

TEST(CliInputsBounded, OneRecordTwiceIsRefused) {
  const std::string d = temp_dir();
  write_dataset(d, tiny("a", 3));
  const auto r = run_jointdyn("fit --data " + d + "/a.csv --data " + d + "/./a.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "the same file as '" + d + "/a.csv', given twice")) << r.err;
}

TEST(CliInputsBounded, SuiteEntriesThatCannotBeReadAreErrorRowsAndNamesStayValidJson) {
  const std::string d = temp_dir();
  fs::create_directory(d + "/folder.csv");
  fs::create_symlink(d + "/gone.csv", d + "/dangling.csv");
  std::ofstream(d + "/caf\xe9.csv") << "time_s,voltage_V,position_rad\n0,0,0\n";  // Latin-1 name, too short to fit
  const std::string o = temp_dir();
  const auto r = run_jointdyn("bench " + d + " --quiet --format json --junit " + o + "/j.xml");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // parses: no type_error.316
  ASSERT_EQ(j["datasets"].size(), 3u);
  EXPECT_EQ(j["datasets"][0]["id"], "caf\\xe9");
  EXPECT_EQ(j["datasets"][1]["id"], "dangling");
  EXPECT_TRUE(has(j["datasets"][1]["message"], "data file is a dangling symbolic link")) << j["datasets"][1];
  EXPECT_EQ(j["datasets"][2]["id"], "folder");
  EXPECT_TRUE(has(j["datasets"][2]["message"], "data file is a directory, not a file")) << j["datasets"][2];
  for (int i = 0; i < 3; ++i) EXPECT_EQ(j["datasets"][i]["status"], "error");
  const std::string xml = slurp(o + "/j.xml");
  EXPECT_TRUE(has(xml, "name=\"caf\\xe9\"")) << xml;
  EXPECT_FALSE(has(xml, "\xe9"));
}

TEST(CliInputsBounded, BaselineNanAndDriftNanAreRefused) {
  const std::string d = temp_dir();
  write_dataset(d, tiny("a", 4));
  const std::string o = temp_dir();
  ASSERT_EQ(run_jointdyn("bench " + d + " --quiet --out " + o + "/base.csv").exit_code, 0);
  auto rows = io::read_results_csv(o + "/base.csv");
  std::string csv = io::results_csv(rows);
  const std::string j = io::format_double(rows[0].J);
  csv.replace(csv.find("," + j + ","), j.size() + 2, ",nan,");
  std::ofstream(o + "/nan.csv") << csv;
  auto r = run_jointdyn("bench " + d + " --quiet --baseline " + o + "/nan.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err << r.out;
  EXPECT_TRUE(has(r.err, "column 'J': \"nan\" is not a finite number")) << r.err;
  r = run_jointdyn("bench " + d + " --quiet --baseline " + o + "/base.csv --drift-sigma nan");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "--drift-sigma")) << r.err;
}

TEST(CliInputsBounded, BusyOrUnwritableOutputsAreFoundBeforeTheRunAndOldResultsStay) {
  const std::string d = temp_dir();
  write_dataset(d, tiny("a", 5));
  const std::string o = temp_dir();
  const std::string out = o + "/night.csv";
  std::ofstream(out) << "previous results\n";
  {
    const int fd = ::open((out + ".lock").c_str(), O_RDWR | O_CREAT, 0644);  // another run holds it
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const auto r = run_jointdyn("bench " + d + " --quiet --out " + out);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(has(r.err, out + ": is being written by another jointdyn run")) << r.err;
    ::close(fd);
  }
  auto r = run_jointdyn("bench " + d + " --quiet --out " + out + " --junit " + o + "/missing/j.xml");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, o + "/missing/j.xml: cannot write output file")) << r.err;
  EXPECT_FALSE(has(r.err, "dataset")) << "refused before the run: " << r.err;
  EXPECT_EQ(slurp(out), "previous results\n");
  EXPECT_FALSE(fs::exists(out + ".journal"));
}

TEST(CliInputsBounded, ResumeRunsAgainADatasetWhoseFileChanged) {
  const std::string d = temp_dir();
  write_dataset(d, tiny("a", 6));
  write_dataset(d, tiny("b", 7));
  const std::string out = temp_dir() + "/r.csv";
  ASSERT_EQ(run_jointdyn("bench " + d + " --quiet --out " + out).exit_code, 0);
  const auto before = io::read_results_csv(out);
  ASSERT_EQ(before.size(), 2u);
  EXPECT_EQ(before[0].data_fingerprint.find(':'), std::to_string(fs::file_size(d + "/a.csv")).size());
  SyntheticDataset changed = tiny("b", 7);
  changed.joint = joint_of(0.004, 0.003);  // another joint, same name
  write_dataset(d, changed);
  const auto r = run_jointdyn("bench " + d + " --resume " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "bench: 1 dataset(s) changed since " + out + " was written, run again: b")) << r.err;
  EXPECT_TRUE(has(r.err, "1 of 2 dataset(s) already done")) << r.err;
  const auto after = io::read_results_csv(out);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(io::row_cells(after[0]), io::row_cells(before[0]));  // a: kept as it was
  EXPECT_NE(after[1].data_fingerprint, before[1].data_fingerprint);
  EXPECT_NEAR(after[1].J, 0.004, 0.004 * 0.05) << "b refitted on its new data";
  const auto again = run_jointdyn("bench " + d + " --quiet --resume " + out + " --format json");  // nothing changed now
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["resume_changed"], nlohmann::json::array());
}

TEST(CliInputsBounded, SimulateBeyondARecordOrADoubleIsRefused) {
  const std::string o = temp_dir();
  auto r = run_jointdyn("simulate configs/paper_joint1.yaml --input frf --points 2000000000 --out " + o + "/f.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "--points 2000000000: at most 50000000 frequencies")) << r.err;
  r = run_jointdyn("simulate configs/paper_joint1.yaml --input step --duration 0.01 --noise-position 1e308 --out " + o +
                   "/s.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "column 'position_rad' row")) << r.err;
  EXPECT_TRUE(has(r.err, "too large for a double")) << r.err;
  EXPECT_TRUE(fs::is_empty(o));
}

TEST(CliInputsBounded, ArmSpeedsBeyondADoubleAreRefusedNotPrintedAsDash) {
  const auto r = run_jointdyn("arm configs/paper_arm_dh.yaml --q 0,0.3,0.5 --qd 1e200,1e200,1e200");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(has(r.err, "--qd: the torques at this state are beyond a double")) << r.err;
  EXPECT_EQ(run_jointdyn("arm configs/paper_arm_dh.yaml --q 0,0.3,0.5 --qd 1,1,1").exit_code, 0);
}

TEST(CliInputsBounded, AHugeInertiaIsStableWhenEveryRootIsInTheLeftHalfPlane) {
  // D + N = 4e14 s^3 + 2.5e17 s^2 + 0.0125 s + 0.1: a2 a1 = 78 a3 a0, so stable (it said UNSTABLE).
  const auto r = run_jointdyn("margins configs/paper_joint1.yaml --set J=1e17");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "closed loop   stable [routh(D+N)]")) << r.out;
}

TEST(CliInputsBounded, ADelaysCappedCrossingListIsSaid) {
  auto r = run_jointdyn("margins configs/paper_joint1.yaml --delay 1e4");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "note          the phase crossings of the delay are endless: the list holds the first 2000 "
                         "and those beside each gain crossover")) << r.out;
  r = run_jointdyn("margins configs/paper_joint1.yaml --delay 1e4 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& joint = j.contains("joints") ? j["joints"][0] : j;
  EXPECT_EQ(joint["crossings_capped"], true);
  EXPECT_NEAR(joint["gm_db"].get<double>(), 0.0, 0.01);  // the crossing where |G| passes 1, not the list's last
  r = run_jointdyn("margins configs/paper_joint1.yaml --delay 0.001 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto k = nlohmann::json::parse(r.out);
  EXPECT_EQ((k.contains("joints") ? k["joints"][0] : k)["crossings_capped"], false);
}

// A loop far too stiff for the arm (Kp = 1e6 V/rad on the PUMA) stops on the integrator's stated
// budget (200 000 steps per simulated second) with exit 1 and the reason, instead of running for
// minutes on 10 million steps.
TEST(CliInputsBounded, AStiffLoopStopsOnTheStatedStepBudget) {
  const RunResult r = run_jointdyn("arm configs/puma560.yaml --simulate --step joint2=0.5 --loop-gain 1e6 --format json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("200 000 steps per simulated second"), std::string::npos) << r.err;
}

// Options that would change nothing are refused (exit 2), and excite's CSV is bounded by the rows a
// record may have, as simulate's is.
TEST(CliInputsBounded, UnusedSimulateOptionsAndHugeExcitationsAreRefused) {
  const RunResult p = run_jointdyn("simulate configs/paper_joint1.yaml --input step --points 2000000000 --out /dev/null");
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("--points: applies to --input frf only"), std::string::npos) << p.err;
  const RunResult e = run_jointdyn("excite configs/puma560.yaml --duration 1e9 --harmonics 5 --base-frequency 0.1 --out /dev/null");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("gives 1e+12 rows: at most 5e7"), std::string::npos) << e.err;
}

}  // namespace
}  // namespace jointdyn::test
