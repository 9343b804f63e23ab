/* busca_exec_mpi.h - what a program run by mpirun needs besides
 * busca_exec_mpi (busca_exec.h).
 *
 * Every rank builds the same grid from the same arguments; rank 0 alone
 * opens the output, plans the resume and writes. The other ranks create no
 * file of their own. A program does, on every rank:
 *
 *   st = set_up(...);                        // read scenario, build grid;
 *                                            // rank 0: open -o, plan start
 *   if (busca_exec_mpi_setup(st, &d) != BUSCA_OK)  // all ranks agree
 *     exit: rank 0 prints d.message (it names the failing rank)
 *   busca_exec_mpi(&def, &sum, &d);          // def.start, shard, shards,
 *                                            // emit, progress, cancel:
 *                                            // read on rank 0 only
 *
 * so a rank that fails to set up (rank 0's output locked by another run,
 * say) ends every rank cleanly instead of leaving the others waiting. */
#ifndef BUSCA_EXEC_MPI_H
#define BUSCA_EXEC_MPI_H

#include "busca_exec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* This process's rank from OpenMPI's environment (OMPI_COMM_WORLD_RANK or
 * PMIX_RANK), 0 when not started by mpirun. Does not initialise MPI. */
int busca_exec_mpi_rank(void);

/* Collective: every rank passes the status of its set-up (and its diag).
 * BUSCA_OK on every rank when all are OK. Otherwise every rank gets the
 * status of the lowest failing rank; on rank 0 diag holds its message
 * ("rank 2: ..." when it is another rank's), on the others diag is empty
 * (rank 0 reports). Initialises MPI (once; finalised at exit). Built
 * without MPI: BUSCA_ERR_UNSUPPORTED. */
busca_status busca_exec_mpi_setup(busca_status status, busca_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
