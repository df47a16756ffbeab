#pragma once
// Thin MPI layer for distributed sweeps. MPI_Init is called only when the process was started by
// an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment), so a plain
// `areabench run` never pays for MPI start-up.
#include <string>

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

}  // namespace areabench::runner::mpi
