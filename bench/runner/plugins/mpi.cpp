// The MPI plugin areabench_plugin_mpi.so: the MPI calls of the sweep protocol
// (bench/runner/include/areabench/runner/mpi.hpp), loaded by mpi::start() only when an MPI
// launcher started the process, so that no other run of areabench loads libmpi.
#include <dlfcn.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "areabench/plugin.hpp"
#include "areabench/runner/mpi.hpp"
#include "areabench/version.hpp"

// Distinct names: mpi.hpp declares the light wrappers of runner::mpi (bench/runner/src/mpi.cpp).
namespace areabench::runner::mpi_plugin {
namespace {

using mpi::World;

constexpr int kTagTask = 101, kTagResult = 102;
World g_world;
bool g_started = false;

// Completes a non-blocking request without spinning: OpenMPI's blocking collectives busy-poll, and
// a rank that finished its share early would burn a core (the one its peer needs when ranks
// share cores) until the slowest rank arrives. Sleeps 50 us, doubling up to 2 ms, between tests.
void wait_politely(MPI_Request& req) {
  int done = 0;
  auto nap = std::chrono::microseconds(50);
  for (MPI_Test(&req, &done, MPI_STATUS_IGNORE); !done; MPI_Test(&req, &done, MPI_STATUS_IGNORE)) {
    std::this_thread::sleep_for(nap);
    nap = std::min(nap * 2, std::chrono::microseconds(2000));
  }
}

// Ipopt's sequential MUMPS (libmpiseq) exports stub MPI_Init, MPI_Comm_rank and MPI_Finalize that
// interpose over OpenMPI's; the profiling names PMPI_* always reach OpenMPI, so start-up and
// shut-down use them. OpenMPI's components (dlopen()ed by MPI_Init) find libmpi's symbols in the
// global scope, and this plugin was loaded RTLD_LOCAL: libmpi (and what it needs) is promoted to
// RTLD_GLOBAL first.
World start() {
  if (g_started) return g_world;
  g_started = true;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&PMPI_Init), &info) && info.dli_fname)
    dlopen(info.dli_fname, RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD);
  int inited = 0;
  PMPI_Initialized(&inited);
  if (!inited) PMPI_Init(nullptr, nullptr);
  g_world.active = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  PMPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  return g_world;
}

void stop() {
  if (!g_world.active) return;
  int fin = 0;
  PMPI_Finalized(&fin);
  if (!fin) PMPI_Finalize();
  g_world.active = false;
}

void send_task(int dest, int index) { MPI_Send(&index, 1, MPI_INT, dest, kTagTask, MPI_COMM_WORLD); }

int recv_task() {
  int index = -1;
  MPI_Request req;
  MPI_Irecv(&index, 1, MPI_INT, 0, kTagTask, MPI_COMM_WORLD, &req);
  wait_politely(req);
  return index;
}

// Payload: the run index as text, a newline, then the result JSON.
void send_result(int index, const std::string& payload) {
  const std::string msg = std::to_string(index) + "\n" + payload;
  MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
}

bool poll_result(int& source, int& index, std::string& payload) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::vector<char> buf(static_cast<size_t>(n));
  MPI_Recv(buf.data(), n, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  source = st.MPI_SOURCE;
  const std::string msg(buf.begin(), buf.end());
  const auto nl = msg.find('\n');
  index = std::stoi(msg.substr(0, nl));
  payload = msg.substr(nl + 1);
  return true;
}

void barrier() {
  if (g_world.active) MPI_Barrier(MPI_COMM_WORLD);
}

// Collective: every rank's blob, in rank order (sizes first, then MPI_Allgatherv of the bytes).
std::vector<std::string> allgather(const std::string& mine) {
  const int size = g_world.size;
  const long long n = static_cast<long long>(mine.size());
  std::vector<long long> sizes(static_cast<size_t>(size));
  MPI_Request req;
  MPI_Iallgather(&n, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD, &req);
  wait_politely(req);
  std::vector<int> counts(static_cast<size_t>(size)), displs(static_cast<size_t>(size));
  long long total = 0;
  for (int r = 0; r < size; ++r) {
    if (sizes[r] > 0x7fffffffLL || total + sizes[r] > 0x7fffffffLL)
      throw std::runtime_error("MPI all-gather: more than 2 GB in one exchange");
    counts[r] = static_cast<int>(sizes[r]);
    displs[r] = static_cast<int>(total);
    total += sizes[r];
  }
  std::vector<char> buf(static_cast<size_t>(std::max(1LL, total)));
  MPI_Iallgatherv(mine.data(), static_cast<int>(n), MPI_CHAR, buf.data(), counts.data(), displs.data(), MPI_CHAR,
                  MPI_COMM_WORLD, &req);
  wait_politely(req);
  std::vector<std::string> out(static_cast<size_t>(size));
  for (int r = 0; r < size; ++r) out[r].assign(buf.data() + displs[r], static_cast<size_t>(counts[r]));
  return out;
}

}  // namespace
}  // namespace areabench::runner::mpi_plugin

AREABENCH_PLUGIN_EXPORT const areabench::Plugin* areabench_plugin() {
  using namespace areabench;
  namespace m = runner::mpi_plugin;
  static const PluginFunction functions[] = {
      plugin_function_entry("start", &m::start),         plugin_function_entry("stop", &m::stop),
      plugin_function_entry("send_task", &m::send_task), plugin_function_entry("recv_task", &m::recv_task),
      plugin_function_entry("send_result", &m::send_result), plugin_function_entry("poll_result", &m::poll_result),
      plugin_function_entry("barrier", &m::barrier), plugin_function_entry("allgather", &m::allgather)};
  static const Plugin plugin{kPluginAbi, kVersion, "MPI", nullptr, 0, functions, std::size(functions), nullptr};
  return &plugin;
}
