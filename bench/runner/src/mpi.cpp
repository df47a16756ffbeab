#include "areabench/runner/mpi.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "areabench/distribute.hpp"
#include "areabench/plugin.hpp"

namespace areabench::runner::mpi {

bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

#if AREABENCH_WITH_MPI

// The MPI calls are in the MPI plugin (bench/runner/plugins/mpi.cpp), loaded by start() only
// under an MPI launcher: any other areabench process never loads libmpi.
namespace {
bool g_loaded = false;
template <class F>
F* mpi_function(const char* name) {
  return plugin_function<F>("mpi", name, "the MPI back end of areabench run");
}
}  // namespace

World start() {
  if (!launched_by_mpirun()) return World{};
  static auto* const f = mpi_function<World()>("start");
  g_loaded = true;
  return f();
}

void stop() {
  if (!g_loaded) return;
  static auto* const f = mpi_function<void()>("stop");
  f();
}

void send_task(int dest, int index) {
  static auto* const f = mpi_function<void(int, int)>("send_task");
  f(dest, index);
}

int recv_task() {
  static auto* const f = mpi_function<int()>("recv_task");
  return f();
}

void send_result(int index, const std::string& payload) {
  static auto* const f = mpi_function<void(int, const std::string&)>("send_result");
  f(index, payload);
}

bool poll_result(int& source, int& index, std::string& payload) {
  static auto* const f = mpi_function<bool(int&, int&, std::string&)>("poll_result");
  return f(source, index, payload);
}

void barrier() {
  if (!g_loaded) return;
  static auto* const f = mpi_function<void()>("barrier");
  f();
}

std::vector<std::string> allgather(const std::string& mine) {
  static auto* const f = mpi_function<std::vector<std::string>(const std::string&)>("allgather");
  return f(mine);
}

#else  // built with AREABENCH_WITH_MPI=OFF: one rank; under a launcher, say why it cannot work

World start() {
  if (launched_by_mpirun())
    throw std::runtime_error("started by an MPI launcher, but this areabench was built without MPI (AREABENCH_WITH_MPI=OFF)");
  return World{};
}
void stop() {}
void send_task(int, int) {}
int recv_task() { return -1; }
void send_result(int, const std::string&) {}
bool poll_result(int&, int&, std::string&) { return false; }
void barrier() {}
std::vector<std::string> allgather(const std::string& mine) { return {mine}; }

#endif

struct DistributionScope::Backend : dist::Backend {
  World w;
  int rank() const override { return w.rank; }
  int size() const override { return w.size; }
  std::vector<std::string> allgather(const std::string& mine) override { return mpi::allgather(mine); }
};

DistributionScope::DistributionScope(const World& w) {
  if (!w.active || w.size < 2) return;
  backend_ = std::make_unique<Backend>();
  backend_->w = w;
  dist::install(backend_.get());
}

DistributionScope::~DistributionScope() {
  if (!backend_) return;
  dist::install(nullptr);
}

}  // namespace areabench::runner::mpi
