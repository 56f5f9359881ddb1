// Open MPI as a Cluster (app/cluster.h). The only folder that includes mpi.h (tests/layering_test.cpp).
#pragma once

#include <memory>

#include "app/cluster.h"

namespace mmrl::app {

/// True when this process was started by mpirun (its environment names a rank).
bool LaunchedByMpirun();

/// Initialises MPI (MPI_THREAD_FUNNELED: rank 0's main thread serves, a second thread works and
/// never calls MPI) and finalises it when destroyed.
std::unique_ptr<Cluster> MakeMpiCluster(int* argc, char*** argv);

}  // namespace mmrl::app
