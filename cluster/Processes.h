#pragma once
/// @file Processes.h  The processes of one run: the ones mpirun started, or this one alone.
/// MPI stays behind this small interface (Processes.cc is the only file that includes mpi.h),
/// and it is joined only when mpirun launched the program: a plain run never initialises it.
/// Without MPI in the build (no Open MPI found), the class is the one-process case.
///
/// Every call but rank(), size() and abort() is collective: each process makes the same calls
/// in the same order, or they wait for each other forever.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sph::cluster {

/// How many processes the launcher (mpirun, srun) says it started, read from its environment
/// (OMPI_COMM_WORLD_SIZE, PMI_SIZE); nothing when not started by one.
std::optional<int> launchedProcesses();

/// Whether this build can join mpirun's processes.
bool builtWithMpi();

class Processes {
public:
    /// Joins mpirun's processes when launched by it, else stands alone.
    /// @throw std::runtime_error when launched as several processes by a build without MPI
    ///        (each copy would do the whole job and write the same files), or when MPI
    ///        cannot start.
    Processes(int& argc, char**& argv);
    /// Leaves MPI (MPI_Finalize) if it was joined.
    ~Processes();
    Processes(const Processes&) = delete;
    Processes& operator=(const Processes&) = delete;

    int rank() const { return mRank; }
    int size() const { return mSize; }
    bool first() const { return mRank == 0; }
    bool distributed() const { return mSize > 1; }

    /// Worker threads a process should use by default: this machine's cores shared among the
    /// processes mpirun put on it (at least 1); 0 when alone (the library's default: all).
    int defaultThreads() const;

    /// "process R of N" for messages (empty when alone).
    std::string label() const;

    /// Sums of every process's @a value.
    std::uint64_t sum(std::uint64_t value) const;
    /// Element by element, the sums of every process's @a values (all of the same length).
    std::vector<std::uint64_t> sum(const std::vector<std::uint64_t>& values) const;
    /// The same for doubles: exact where at most one process's entry is not zero.
    std::vector<double> sum(const std::vector<double>& values) const;
    /// The largest of every process's @a value.
    int max(int value) const;
    float max(float value) const;
    double max(double value) const;
    /// The first process's @a text, on every process.
    std::string broadcast(const std::string& text) const;
    /// Sends @a outgoing[r] to process r (one entry per process, empty for none) and returns
    /// what each process sent to this one, by rank.
    std::vector<std::string> exchange(const std::vector<std::string>& outgoing) const;
    /// Every process's @a text in rank order, on the first process; empty on the others.
    std::vector<std::string> gather(const std::string& text) const;
    /// Waits for every process.
    void barrier() const;

    /// Stops every process of the run with exit status @a code (MPI_Abort); a plain exit when
    /// alone. For a failure on one process that the others cannot know of.
    [[noreturn]] void abort(int code) const;

    /// Wall seconds this process has spent in the calls above (its main thread's): the
    /// time it waited for the others, and moved data.
    double waitedSeconds() const { return mWaited; }

private:
    /// Adds the wall time of its scope to a counter.
    struct Waiting {
        explicit Waiting(double& total) : total(total), start(std::chrono::steady_clock::now()) {}
        ~Waiting() {
            total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        double& total;
        std::chrono::steady_clock::time_point start;
    };
    /// Every process's @a values summed (or their largest), element by element.
    template <typename T> std::vector<T> reduce(std::vector<T> values, bool largest) const;

    mutable double mWaited = 0.0;
    int mRank = 0;
    int mSize = 1;
    bool mJoined = false;
};

} // namespace sph::cluster
