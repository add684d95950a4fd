#include "Processes.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#ifdef SPH_WITH_MPI
#include <mpi.h>
#endif

namespace sph::cluster {
namespace {

std::optional<int> environmentInt(const char* name) {
    const char* value = std::getenv(name);
    if (!value || !*value)
        return std::nullopt;
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (*end != '\0' || n < 0 || n > 1 << 24)
        return std::nullopt;
    return static_cast<int>(n);
}

#ifdef SPH_WITH_MPI
void check(int status, const char* what) {
    if (status != MPI_SUCCESS) {
        char text[MPI_MAX_ERROR_STRING];
        int length = 0;
        MPI_Error_string(status, text, &length);
        throw std::runtime_error(std::string(what) + ": " + std::string(text, length));
    }
}
#endif

} // namespace

std::optional<int> launchedProcesses() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
        if (const std::optional<int> n = environmentInt(name))
            return n;
    return std::nullopt;
}

bool builtWithMpi() {
#ifdef SPH_WITH_MPI
    return true;
#else
    return false;
#endif
}

Processes::Processes(int& argc, char**& argv) {
    const std::optional<int> launched = launchedProcesses();
    if (!launched)
        return;
#ifdef SPH_WITH_MPI
    check(MPI_Init(&argc, &argv), "MPI_Init");
    mJoined = true;
    // Errors come back as codes (turned into exceptions above) instead of killing the run.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    check(MPI_Comm_rank(MPI_COMM_WORLD, &mRank), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &mSize), "MPI_Comm_size");
#else
    (void)argc;
    (void)argv;
    if (*launched > 1)
        throw std::runtime_error(
            "started as " + std::to_string(*launched) +
            " processes (mpirun), but this build has no MPI: each would do the whole job and "
            "write the same files. Install libopenmpi-dev (scripts/install-deps.sh) and build "
            "again, or run one process.");
#endif
}

Processes::~Processes() {
#ifdef SPH_WITH_MPI
    if (mJoined)
        MPI_Finalize();
#endif
}

int Processes::defaultThreads() const {
    if (!distributed())
        return 0;
    const int local = environmentInt("OMPI_COMM_WORLD_LOCAL_SIZE").value_or(mSize);
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    return cores > local ? cores / std::max(local, 1) : 1;
}

std::string Processes::label() const {
    if (!distributed())
        return {};
    return "process " + std::to_string(mRank) + " of " + std::to_string(mSize);
}

std::uint64_t Processes::sum(std::uint64_t value) const {
#ifdef SPH_WITH_MPI
    if (mJoined) {
        std::uint64_t total = 0;
        check(MPI_Allreduce(&value, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD),
              "MPI_Allreduce");
        return total;
    }
#endif
    return value;
}

int Processes::max(int value) const {
#ifdef SPH_WITH_MPI
    if (mJoined) {
        int largest = 0;
        check(MPI_Allreduce(&value, &largest, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD),
              "MPI_Allreduce");
        return largest;
    }
#endif
    return value;
}

std::vector<std::string> Processes::gather(const std::string& text) const {
#ifdef SPH_WITH_MPI
    if (mJoined) {
        if (text.size() > static_cast<std::size_t>(1) << 30)
            throw std::length_error("Processes::gather: more than 1 GiB from one process");
        const int length = static_cast<int>(text.size());
        std::vector<int> lengths(first() ? mSize : 0), offsets(first() ? mSize : 0);
        check(MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD),
              "MPI_Gather");
        std::string all;
        if (first()) {
            std::size_t total = 0;
            for (int r = 0; r < mSize; ++r) {
                offsets[r] = static_cast<int>(total);
                total += static_cast<std::size_t>(lengths[r]);
            }
            if (total > static_cast<std::size_t>(1) << 30)
                throw std::length_error("Processes::gather: more than 1 GiB in all");
            all.resize(total);
        }
        check(MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(),
                          offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD),
              "MPI_Gatherv");
        std::vector<std::string> parts;
        for (int r = 0; first() && r < mSize; ++r)
            parts.push_back(all.substr(static_cast<std::size_t>(offsets[r]),
                                       static_cast<std::size_t>(lengths[r])));
        return parts;
    }
#endif
    return {text};
}

void Processes::barrier() const {
#ifdef SPH_WITH_MPI
    if (mJoined)
        check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
#endif
}

void Processes::abort(int code) const {
    std::fflush(stdout);
    std::fflush(stderr);
#ifdef SPH_WITH_MPI
    if (mJoined && distributed())
        MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
}

} // namespace sph::cluster
