// jointdyn/cli/main.cpp: one try, exit codes 0 ok, 1 numerical/criteria failure, 2 bad input.
#include <algorithm>
#include <cctype>
#include <iostream>

#include "cli/command_registry.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"
#include "io/text/text.hpp"

namespace jointdyn::cli {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> r;
  return r;
}

namespace {
// Did-you-mean lines for what CLI11 could not place: no command, an unknown command (the closest
// command name, if near) or unknown --flags (closest option of the subcommand in use). Empty when
// there is nothing to add.
std::string parse_hints(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> commands;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; })) commands.push_back(c->get_name());
  std::string list;
  for (const auto& c : commands) list += (list.empty() ? "" : ", ") + c;
  if (argc < 2) return "error: no command given; commands: " + list + "\n";
  const std::string first = argv[1];
  if (first[0] != '-' && std::find(commands.begin(), commands.end(), first) == commands.end()) {
    // CLI11 takes a later word for the command (`help margins` runs into margins): the first word
    // is what is wrong. A did-you-mean only for a near miss: 'xyz' is 3 edits from 'arm' too.
    if (first == "help")
      return "error: `jointdyn help` is not a command: use `jointdyn --help` or `jointdyn COMMAND --help`; commands: " +
             list + "\n";
    const std::string hint = io::near_match(first, commands);
    return "error: unknown command '" + first + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
           "; commands: " + list + "\n";
  }
  if (app.get_subcommands().empty()) return "";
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
    const std::string hint = io::near_match(a, names);
    out += "error: unknown option '" + a + "' for `jointdyn " + sub->get_name() + "`" +
           (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "\n";
  }
  return out;
}
}  // namespace
}  // namespace jointdyn::cli

int main(int argc, char** argv) {
  using namespace jointdyn;
  // A run is short: from the first allocation on (the CSV text's pages then serve the fit).
  retain_freed_memory();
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
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // The command whose --help to point at: the one typed first, or the one `help` asks about
    // (CLI11 takes a later word for the command in `jointdyn xyz margins`: not what was asked for).
    const std::string cmd = app.get_subcommands().empty() ? "" : app.get_subcommands().back()->get_name();
    const bool typed = argc >= 2 && (cmd == argv[1] || (argc >= 3 && std::string(argv[1]) == "help" && cmd == argv[2]));
    const std::string sub = typed ? " " + cmd : "";
    // A mistyped command or --flag gets one message, the did-you-mean, instead of CLI11's "A
    // subcommand is required" / "The following arguments were not expected" after it. A mistyped
    // --flag without a positional CONFIG has its value taken as CONFIG (`margins --num 1 --fromat
    // json` -> "CONFIG: no such file: json"): the unknown flag is the error to report.
    const std::string hints = cli::parse_hints(app, argc, argv);
    if (!hints.empty()) {
      std::cerr << hints << "Run `jointdyn" << sub << " --help` for more information.\n";
      return 2;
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
      std::cerr << "error: " << msg << "\nRun `jointdyn" << sub << " --help` for more information.\n";
      return 2;
    }
    std::cerr << "error: " << e.what() << "\nRun `jointdyn" << sub << " --help` for more information.\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
