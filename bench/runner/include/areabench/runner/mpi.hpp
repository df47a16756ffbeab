#pragma once
// Thin MPI layer for distributed sweeps. MPI_Init is called only when the process was started by
// an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment), so a plain
// `areabench run` never pays for MPI start-up.
#include <memory>
#include <string>
#include <vector>

namespace areabench::runner::mpi {

struct World {
  bool active = false;  // MPI initialised by us
  int rank = 0, size = 1;
};

bool launched_by_mpirun();
World start();   // idempotent
void stop();     // MPI_Finalize if start() initialised MPI

// Point-to-point messages of the sweep protocol (tags inside). A task is a run index, -1 = stop.
void send_task(int dest, int index);
int recv_task();
void send_result(int index, const std::string& payload);
// Non-blocking: true when a result arrived (fills source rank, run index and payload).
bool poll_result(int& source, int& index, std::string& payload);
void barrier();
// Collective: every rank's blob, in rank order.
std::vector<std::string> allgather(const std::string& mine);
// The MPI world as a Monte-Carlo distribution back end (areabench/distribute.hpp): installs it on
// the calling thread while alive (when w has >= 2 ranks).
class DistributionScope {
 public:
  explicit DistributionScope(const World& w);
  ~DistributionScope();
  DistributionScope(const DistributionScope&) = delete;
  DistributionScope& operator=(const DistributionScope&) = delete;

 private:
  struct Backend;
  std::unique_ptr<Backend> backend_;
};

}  // namespace areabench::runner::mpi
