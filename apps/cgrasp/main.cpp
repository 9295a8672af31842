// cgrasp: the reference controller tool. Subcommands live in commands/, one file each.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "command_registry.hpp"

namespace {

// The first word naming no subcommand where one is required ("cgrasp grap", "cgrasp world
// integrat"); CLI11 alone says only "A subcommand is required". Empty when there is none.
std::string unknown_subcommand(CLI::App& app, int argc, char** argv) {
  CLI::App* level = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    CLI::App* sub = nullptr;
    for (CLI::App* s : level->get_subcommands([](CLI::App*) { return true; })) {
      if (s->check_name(word)) sub = s;
    }
    if (sub != nullptr) {
      level = sub;
      continue;
    }
    if (level->get_require_subcommand_min() == 0) return {};
    std::string known;
    for (CLI::App* s : level->get_subcommands([](CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + s->get_name();
    }
    return "unknown subcommand '" + word.substr(0, 64) + "' of '" + level->get_name() + "' (known: " + known + ")";
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cgrasp: fast C-shape grasping of unknown objects on a UR5 with an "
               "under-actuated gripper", "cgrasp"};
  app.set_version_flag("--version", "cgrasp " CGRASP_VERSION);
  app.require_subcommand(1);
  cgrasp::app::add_registered_commands(app);
  if (const std::string unknown = unknown_subcommand(app, argc, argv); !unknown.empty()) {
    std::fprintf(stderr, "cgrasp: %s\nRun with --help for more information.\n", unknown.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // CLI11 reports --help / --version as "errors" with code 0; usage errors exit 2.
    return code == 0 ? 0 : 2;
  }
  return cgrasp::app::exit_code();
}
