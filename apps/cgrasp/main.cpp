// cgrasp: the reference controller tool. Subcommands live in commands/, one file each.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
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

// The first option word that neither the subcommand it follows nor a parent knows ("cgrasp
// grasp --no-such-option"): CLI11 reports a missing required argument before such a word, and
// then never names it. Words that read as numbers are option values ("--resolution -1").
std::string unknown_option(CLI::App& app, int argc, char** argv) {
  CLI::App* level = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.size() < 2 || word[0] != '-') {
      for (CLI::App* s : level->get_subcommands([](CLI::App*) { return true; })) {
        if (s->check_name(word)) level = s;
      }
      continue;
    }
    char* end = nullptr;
    (void)std::strtod(word.c_str(), &end);
    if (end != word.c_str() && *end == '\0') continue;
    const std::string name = word.substr(0, word.find('='));
    bool known = false;
    for (CLI::App* a = level; a != nullptr && !known; a = a->get_parent())
      known = a->get_option_no_throw(name) != nullptr;
    if (!known) return "unknown option '" + name.substr(0, 64) + "' of '" + level->get_name() + "'";
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cgrasp: fast C-shape grasping of unknown objects on a UR5 with an "
      "under-actuated gripper",
      "cgrasp"};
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
    if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
      if (const std::string unknown = unknown_option(app, argc, argv); !unknown.empty()) {
        std::fprintf(stderr, "cgrasp: %s\nRun with --help for more information.\n", unknown.c_str());
        return 2;
      }
    }
    const int code = app.exit(e);
    // CLI11 reports --help / --version as "errors" with code 0; usage errors exit 2.
    return code == 0 ? 0 : 2;
  }
  return cgrasp::app::exit_code();
}
