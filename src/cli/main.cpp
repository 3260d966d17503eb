// jointdyn/cli/main.cpp: one try, exit codes 0 ok, 1 numerical/criteria failure, 2 bad input.
#include <algorithm>
#include <iostream>

#include "cli/command_registry.hpp"
#include "core/error.hpp"

namespace jointdyn::cli {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> r;
  return r;
}
}  // namespace jointdyn::cli

int main(int argc, char** argv) {
  using namespace jointdyn;
  CLI::App app{
      "jointdyn: model, analyse, identify and design DC-motor-driven robot joints.\n"
      "Exact Bode data and margins from polynomial roots; see `jointdyn <command> --help`.\n"
      "Exit codes: 0 ok, 1 the run is valid but fails its criteria (or a solver failed), 2 bad input."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("jointdyn 0.1.0"));
  app.footer("Examples:\n"
             "  jointdyn sweep configs/paper_joint1.yaml           # the paper's Table 3\n"
             "  jointdyn margins configs/paper_joint1.yaml --format json\n"
             "  jointdyn margins --num \"0.1\" --den \"4e-6 0.002504 0.0125 0\"\n"
             "  jointdyn bode configs/paper_joint2.yaml --out bode.csv --plot bode.svg");
  int exit_code = 0;
  auto& reg = cli::command_registry();
  std::sort(reg.begin(), reg.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& e : reg) e.add(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
