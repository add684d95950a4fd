# Sourced by the MPI tests: mpirun as the CI machine runs it. Root is allowed (a minimal Debian
# container runs everything as root); more processes than cores; shared memory without the
# single-copy mechanism, which needs ptrace rights a container may not grant.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
export OMPI_MCA_rmaps_base_oversubscribe=1
# run_mpi N PROGRAM ARGS...: PROGRAM on N processes of this machine.
run_mpi() {
    local n=$1
    shift
    mpirun --oversubscribe -np "$n" "$@"
}
