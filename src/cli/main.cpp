// jointdyn/cli/main.cpp: one try, exit codes 0 ok, 1 numerical/criteria failure, 2 bad input.
#include <algorithm>
#include <cctype>
#include <iostream>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cli/command_registry.hpp"
#include "core/error.hpp"
#include "io/text.hpp"

namespace jointdyn::cli {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> r;
  return r;
}

namespace {
// Did-you-mean lines for what CLI11 could not place: an unknown subcommand (closest command name)
// or unknown --flags (closest option of the subcommand in use). Empty when there is nothing to add.
std::string parse_hints(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> commands;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; })) commands.push_back(c->get_name());
  if (app.get_subcommands().empty()) {
    if (argc < 2 || argv[1][0] == '-') return "";
    const std::string hint = io::closest_match(argv[1], commands);
    std::string list;
    for (const auto& c : commands) list += (list.empty() ? "" : ", ") + c;
    return "error: unknown command '" + std::string(argv[1]) + "'" +
           (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; commands: " + list + "\n";
  }
  CLI::App* sub = app.get_subcommands().back();
  std::vector<std::string> names;
  for (const CLI::Option* o : sub->get_options())
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
  std::string out;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") break;  // positionals follow
    if (a.rfind("--", 0) != 0) continue;
    a = a.substr(0, a.find('='));
    if (std::find(names.begin(), names.end(), a) != names.end()) continue;
    const std::string hint = io::closest_match(a, names);
    out += "error: unknown option '" + a + "' for `jointdyn " + sub->get_name() + "`" +
           (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "\n";
  }
  return out;
}
}  // namespace
}  // namespace jointdyn::cli

int main(int argc, char** argv) {
  using namespace jointdyn;
#ifdef __GLIBC__
  // A run is short: freed memory stays in the process for the next allocation (the CSV text's
  // pages for the fit's buffers) instead of going back to the kernel and faulting in again, as
  // FitOptions::retain_freed_memory does for a fit, but from the first allocation on.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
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
    // A mistyped --flag without a positional CONFIG has its value taken as CONFIG (`margins --num 1
    // --fromat json` -> "CONFIG: no such file: json"): the unknown flag is the error to report.
    const bool misplaced = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr ||
                           dynamic_cast<const CLI::ValidationError*>(&e) != nullptr;
    if (misplaced || (app.get_subcommands().empty() && argc >= 2 && argv[1][0] != '-')) {
      // A mistyped command or --flag gets one message, the did-you-mean, instead of CLI11's
      // "A subcommand is required" / "The following arguments were not expected" after it.
      const std::string hints = cli::parse_hints(app, argc, argv);
      if (!hints.empty()) {
        const std::string sub = app.get_subcommands().empty() ? "" : " " + app.get_subcommands().back()->get_name();
        std::cerr << hints << "Run `jointdyn" << sub << " --help` for more information.\n";
        return 2;
      }
    }
    if (dynamic_cast<const CLI::ValidationError*>(&e) != nullptr) {
      // A positional (CONFIG, FIT) is reported by CLI11 under its alias (--config): name it as typed.
      std::string msg = e.what();
      const size_t colon = msg.find(": ");
      if (!app.get_subcommands().empty() && colon != std::string::npos && msg.rfind("--", 0) == 0) {
        const std::string flag = msg.substr(0, colon);
        const CLI::Option* o = app.get_subcommands().back()->get_option_no_throw(flag);
        const bool flag_given = std::any_of(argv + 1, argv + argc, [&](const char* a) {
          const std::string s(a);
          return s == flag || s.rfind(flag + "=", 0) == 0;
        });
        if (o && o->get_positional() && !flag_given) {
          std::string name = o->get_name(true, false);
          for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
          msg = name + msg.substr(colon);
        }
      }
      const std::string sub = app.get_subcommands().empty() ? "" : " " + app.get_subcommands().back()->get_name();
      std::cerr << "error: " << msg << "\nRun `jointdyn" << sub << " --help` for more information.\n";
      return 2;
    }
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
