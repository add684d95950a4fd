#include "Processes.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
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

#ifdef SPH_WITH_MPI
namespace {
template <typename T> MPI_Datatype datatype();
template <> MPI_Datatype datatype<std::uint64_t>() { return MPI_UINT64_T; }
template <> MPI_Datatype datatype<double>() { return MPI_DOUBLE; }
template <> MPI_Datatype datatype<float>() { return MPI_FLOAT; }
template <> MPI_Datatype datatype<int>() { return MPI_INT; }
} // namespace
#endif

template <typename T>
std::vector<T> Processes::reduce(std::vector<T> values, bool largest) const {
#ifdef SPH_WITH_MPI
    if (mJoined) {
        const Waiting timed(mWaited);
        std::vector<T> out(values.size());
        check(MPI_Allreduce(values.data(), out.data(), static_cast<int>(values.size()),
                            datatype<T>(), largest ? MPI_MAX : MPI_SUM, MPI_COMM_WORLD),
              "MPI_Allreduce");
        return out;
    }
#endif
    (void)largest;
    return values;
}

std::uint64_t Processes::sum(std::uint64_t value) const { return reduce<std::uint64_t>({value}, false)[0]; }
std::vector<std::uint64_t> Processes::sum(const std::vector<std::uint64_t>& values) const {
    return reduce(values, false);
}
std::vector<double> Processes::sum(const std::vector<double>& values) const {
    return reduce(values, false);
}
int Processes::max(int value) const { return reduce<int>({value}, true)[0]; }
float Processes::max(float value) const { return reduce<float>({value}, true)[0]; }
double Processes::max(double value) const { return reduce<double>({value}, true)[0]; }

std::string Processes::broadcast(const std::string& text) const {
#ifdef SPH_WITH_MPI
    if (mJoined) {
        const Waiting timed(mWaited);
        unsigned long long length = text.size();
        check(MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
        if (length > 1ull << 30)
            throw std::length_error("Processes::broadcast: more than 1 GiB");
        std::string all = first() ? text : std::string(length, '\0');
        check(MPI_Bcast(all.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD),
              "MPI_Bcast");
        return all;
    }
#endif
    return text;
}

std::vector<std::string> Processes::exchange(const std::vector<std::string>& outgoing) const {
    if (outgoing.size() != static_cast<std::size_t>(mSize))
        throw std::invalid_argument("Processes::exchange: " + std::to_string(outgoing.size()) +
                                    " messages for " + std::to_string(mSize) + " processes");
#ifdef SPH_WITH_MPI
    if (mJoined) {
        const Waiting timed(mWaited);
        std::vector<int> sendCounts(mSize), sendOffsets(mSize), recvCounts(mSize),
            recvOffsets(mSize);
        std::size_t sent = 0;
        for (int r = 0; r < mSize; ++r) {
            sendOffsets[r] = static_cast<int>(sent);
            sendCounts[r] = static_cast<int>(outgoing[r].size());
            sent += outgoing[r].size();
        }
        if (sent > std::size_t(1) << 30)
            throw std::length_error("Processes::exchange: more than 1 GiB from one process");
        std::string send;
        send.reserve(sent);
        for (const std::string& part : outgoing) send += part;
        check(MPI_Alltoall(sendCounts.data(), 1, MPI_INT, recvCounts.data(), 1, MPI_INT,
                           MPI_COMM_WORLD),
              "MPI_Alltoall");
        std::size_t received = 0;
        for (int r = 0; r < mSize; ++r) {
            recvOffsets[r] = static_cast<int>(received);
            received += static_cast<std::size_t>(recvCounts[r]);
        }
        if (received > std::size_t(1) << 30)
            throw std::length_error("Processes::exchange: more than 1 GiB to one process");
        std::string recv(received, '\0');
        check(MPI_Alltoallv(send.data(), sendCounts.data(), sendOffsets.data(), MPI_CHAR,
                            recv.data(), recvCounts.data(), recvOffsets.data(), MPI_CHAR,
                            MPI_COMM_WORLD),
              "MPI_Alltoallv");
        std::vector<std::string> incoming(mSize);
        for (int r = 0; r < mSize; ++r)
            incoming[r] = recv.substr(static_cast<std::size_t>(recvOffsets[r]),
                                      static_cast<std::size_t>(recvCounts[r]));
        return incoming;
    }
#endif
    return outgoing;
}

std::vector<std::string> Processes::gather(const std::string& text) const {
#ifdef SPH_WITH_MPI
    if (mJoined) {
        const Waiting timed(mWaited);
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
    if (mJoined) {
        const Waiting timed(mWaited);
        check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
    }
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
