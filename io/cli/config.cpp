// `auvgrav config keys`: the key reference of the processing configuration and the scenario files, from the
// schema that the readers use (io/config_schema.hpp). `--markdown` gives the README's section.
#include "auvgrav/io/config/config_schema.hpp"
#include "cli/commands.hpp"

#include <iostream>

namespace auvgrav::cli {

void add_config(CLI::App& app, Context& /*ctx*/) {
  auto* config = app.add_subcommand("config", "The configuration schema");
  config->require_subcommand(1);
  auto* keys = config->add_subcommand(
      "keys", "Every key of the processing configuration and of the scenario files: type, unit, range, default");
  static bool markdown = false;
  keys->add_flag("--markdown", markdown, "Markdown tables, as in the README's key reference");
  keys->callback([] { io::schema::write_key_reference(std::cout, markdown); });
}

}  // namespace auvgrav::cli
