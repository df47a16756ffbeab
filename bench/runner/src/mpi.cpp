#include "areabench/runner/mpi.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#if AREABENCH_WITH_MPI
#include <mpi.h>
#endif

namespace areabench::runner::mpi {

bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

#if AREABENCH_WITH_MPI

// Ipopt's sequential MUMPS (libmpiseq) exports stub MPI_Init, MPI_Comm_rank and MPI_Finalize that
// interpose over OpenMPI's; the profiling names PMPI_* always reach OpenMPI, so start-up and
// shut-down use them.
namespace {
constexpr int kTagTask = 101, kTagResult = 102;
World g_world;
bool g_started = false;
}  // namespace

World start() {
  if (g_started) return g_world;
  g_started = true;
  if (!launched_by_mpirun()) return g_world;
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
  MPI_Recv(&index, 1, MPI_INT, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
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

#endif

}  // namespace areabench::runner::mpi
