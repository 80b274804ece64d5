/* cli_mpi.h - the MPI work-distribution engine of the program (the
 * library links no MPI; ema_sweep_exec.h).  Only sweep and uq use it,
 * after their MPI_Init. */
#ifndef CLI_MPI_H
#define CLI_MPI_H

#include "ema_sweep_exec.h"

/* Over the ranks of MPI_COMM_WORLD, dynamically: rank 0 exposes a
 * counter in an MPI window and every rank takes the next index of the
 * to-do list with MPI_Fetch_and_op (passive target, shared lock), so no
 * rank idles while points of different cost remain; every rank computes,
 * rank 0 included; results travel to rank 0 (MPI_Send of the plain result
 * record), which polls for them between its own points and from inside a
 * long one.  rank and size are 0 and 1 before MPI_Init. */
extern const ema_exec_engine cli_mpi_engine;

#endif
