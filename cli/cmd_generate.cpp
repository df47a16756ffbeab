// areabench generate FAMILY --count N --seed S --out DIR: random, physically plausible instances.
#include <fmt/format.h>
#include <iostream>

#include "areabench/runner/generate.hpp"
#include "areabench/status_line.hpp"
#include "common.hpp"

namespace areabench::cli {

void add_generate(CLI::App& app) {
  std::string fams;
  for (const auto& f : runner::generator_families()) fams += (fams.empty() ? "" : ", ") + f;
  auto* c = app.add_subcommand("generate", "Write random but plausible instance files (families: " + fams + ")");
  struct Opts {
    std::string family, out;
    int count = 1;
    std::uint64_t seed = 1;
  };
  auto o = std::make_shared<Opts>();
  std::string points;  // one line per family point, with what it varies
  for (const auto& f : runner::generator_families()) points += "\n    " + f + ": " + runner::generator_family_help(f);
  c->add_option("FAMILY", o->family, "instance family point, one of:" + points)->required();
  c->add_option("--count,-n", o->count, "number of instances (default 1)")->check(CLI::Range(1, 100000));
  c->add_option("--seed", o->seed, "random seed (default 1)");
  c->add_option("--out,-o", o->out, "output folder")->required();
  c->callback([=] {
    StatusLine status("generate " + o->family);  // stderr, on a terminal only
    const auto files = runner::generate_instances(o->family, o->count, o->seed, o->out, [&](int i, const std::string& p) {
      status.update(fmt::format("{}/{} {}", i + 1, o->count, p));
    });
    status.close();
    for (const auto& p : files) std::cout << p << "\n";
  });
}

}  // namespace areabench::cli
