// areabench generate FAMILY --count N --seed S --out DIR: random, physically plausible instances.
#include <iostream>

#include "areabench/runner/generate.hpp"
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
  c->add_option("FAMILY", o->family, "instance family point (see `areabench generate --help`): " + fams)->required();
  c->add_option("--count,-n", o->count, "number of instances (default 1)")->check(CLI::Range(1, 100000));
  c->add_option("--seed", o->seed, "random seed (default 1)");
  c->add_option("--out,-o", o->out, "output folder")->required();
  c->callback([=] {
    for (const auto& p : runner::generate_instances(o->family, o->count, o->seed, o->out)) std::cout << p << "\n";
  });
}

}  // namespace areabench::cli
