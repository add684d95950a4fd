#include "Slabs.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <stdexcept>

namespace sph {
namespace {

/// Calls fn(array) for each per-particle array that travels with a particle between processes:
/// x, v, [rho,] id, then the carried fields.
template <typename Fn>
void forEachArray(FluidParticles& f, bool withDensity, const Fn& fn) {
    fn(f.x);
    fn(f.v);
    if (withDensity) fn(f.rho);
    fn(f.id);
    for (std::size_t k = 0; k < f.carried.count(); ++k) fn(f.carried[k]);
}

template <typename Fn>
void forEachArray(const FluidParticles& f, bool withDensity, const Fn& fn) {
    fn(f.x);
    fn(f.v);
    if (withDensity) fn(f.rho);
    fn(f.id);
    for (std::size_t k = 0; k < f.carried.count(); ++k) fn(f.carried[k]);
}

template <typename T>
void putBytes(std::string& out, const T* data, std::size_t count) {
    const std::size_t at = out.size();
    out.resize(at + count * sizeof(T));
    if (count) std::memcpy(&out[at], static_cast<const void*>(data), count * sizeof(T));
}

/// A message is a sequence of chunks: a particle count, then each array's values for them.
/// Appends particles [begin, end) of @a f.
void packRange(const FluidParticles& f, std::size_t begin, std::size_t end, bool withDensity,
               std::string& out) {
    const std::uint64_t count = end - begin;
    putBytes(out, &count, 1);
    forEachArray(f, withDensity, [&](const auto& array) { putBytes(out, array.data() + begin, count); });
}

/// Appends the particles @a indices of @a f, in that order.
void packIndices(const FluidParticles& f, const std::vector<std::uint32_t>& indices,
                 bool withDensity, std::string& out) {
    const std::uint64_t count = indices.size();
    putBytes(out, &count, 1);
    forEachArray(f, withDensity, [&](const auto& array) {
        using T = typename std::decay_t<decltype(array)>::value_type;
        std::vector<T> picked(indices.size());
        for (std::size_t k = 0; k < indices.size(); ++k) picked[k] = array[indices[k]];
        putBytes(out, picked.data(), picked.size());
    });
}

/// The particles of a message (all its chunks).
std::size_t countIn(const std::string& in, bool withDensity, const FluidParticles& f) {
    std::size_t perParticle = 0;
    forEachArray(f, withDensity, [&](const auto& array) {
        perParticle += sizeof(typename std::decay_t<decltype(array)>::value_type);
    });
    std::size_t at = 0, total = 0;
    while (at < in.size()) {
        std::uint64_t count = 0;
        if (at + sizeof count > in.size())
            throw std::runtime_error("Slabs: a message from another process is cut short");
        std::memcpy(&count, &in[at], sizeof count);
        at += sizeof count + count * perParticle;
        total += count;
    }
    if (at != in.size())
        throw std::runtime_error("Slabs: a message from another process is cut short");
    return total;
}

/// Writes the particles of message @a in into @a f's arrays from index @a at on (the arrays
/// must be long enough; countIn() says how many).
void unpackAt(const std::string& in, bool withDensity, FluidParticles& f, std::size_t at) {
    std::size_t pos = 0;
    while (pos < in.size()) {
        std::uint64_t count = 0;
        std::memcpy(&count, &in[pos], sizeof count);
        pos += sizeof count;
        forEachArray(f, withDensity, [&](auto& array) {
            using T = typename std::decay_t<decltype(array)>::value_type;
            if (count) std::memcpy(static_cast<void*>(array.data() + at), &in[pos], count * sizeof(T));
            pos += count * sizeof(T);
        });
        at += count;
    }
}

/// Appends the particles of @a in to @a f.
void unpackAppend(const std::string& in, bool withDensity, FluidParticles& f) {
    const std::size_t n = f.size(), added = countIn(in, withDensity, f);
    if (added == 0) return;
    f.resize(n + added);
    unpackAt(in, withDensity, f, n);
}

} // namespace

Slabs::Slabs(const cluster::Processes& processes, int layers)
    : mProcesses(processes), mLayers(layers), mFirst(processes.size() + 1, 0),
      mWeight(static_cast<std::size_t>(processes.size()), 1.0 / processes.size()),
      mSendTo(processes.size()), mReceiveFrom(processes.size()) {
    if (layers < 1)
        throw std::invalid_argument("Slabs: no layers to split");
    mFirst.back() = layers;
}

void Slabs::weigh() {
    // This process's busy time since the last call: the wall time less its waits for the
    // others, for the particles it owned over that time.
    const Clock::time_point now = Clock::now();
    const double waited = mProcesses.waitedSeconds();
    if (mMeasuring) {
        mBusy += std::chrono::duration<double>(now - mSince).count() - (waited - mWaitedSince);
        mSteps += double(mOwnEnd - mOwnBegin);
    }
    mSince = now;
    mWaitedSince = waited;
    mMeasuring = true;
    if (++mCalls % kWeighEvery != 0) return;
    // Every process's rate, the same on all of them, so that all split alike.
    const std::size_t me = static_cast<std::size_t>(mProcesses.rank());
    std::vector<double> rate(mWeight.size(), 0.0);
    rate[me] = mBusy > 0.0 ? mSteps / mBusy : 0.0;
    rate = mProcesses.sum(rate);
    mBusy = mSteps = 0.0;
    double sum = 0.0;
    for (double r : rate) {
        if (!(r > 0.0) || !std::isfinite(r)) return; // a process without work: keep the weights
        sum += r;
    }
    // The shares the rates ask for, none below a tenth of an even one.
    const double n = double(mWeight.size());
    double norm = 0.0;
    for (std::size_t r = 0; r < mWeight.size(); ++r) {
        mWeight[r] = std::max(rate[r] / sum, 0.1 / n);
        norm += mWeight[r];
    }
    for (double& w : mWeight) w /= norm;
}

int Slabs::ownerOf(int layer) const {
    for (int r = 0; r < mProcesses.size(); ++r)
        if (layer >= mFirst[r] && layer < mFirst[r + 1])
            return r;
    throw std::logic_error("Slabs: layer " + std::to_string(layer) + " has no owner");
}

void Slabs::distribute(FluidParticles& f, NeighborGrid& grid) {
    const int me = mProcesses.rank(), processes = mProcesses.size();
    // The particles this process holds as its own: the last owned range, or all of them.
    const std::size_t begin = mReplicated ? 0 : mOwnBegin;
    const std::size_t end = mReplicated ? f.size() : mOwnEnd;
    std::vector<int> layer(end - begin);
    std::vector<std::uint64_t> count(static_cast<std::size_t>(mLayers), 0);
    for (std::size_t i = begin; i < end; ++i) {
        layer[i - begin] = grid.layerOf(f.x[i]);
        ++count[static_cast<std::size_t>(layer[i - begin])];
    }
    if (!mReplicated) {
        weigh();
        count = mProcesses.sum(count);
    }
    // Process r's slab starts at the layer boundary closest to its share of the particles
    // below it (the weights of the processes before it; not before the previous slab's start).
    std::uint64_t total = 0;
    for (std::uint64_t c : count) total += c;
    mTotal = static_cast<std::size_t>(total);
    std::uint64_t below = 0; // the particles below layer l
    int l = 0;
    double share = 0.0;
    for (int r = 1; r < processes; ++r) {
        share += mWeight[static_cast<std::size_t>(r - 1)];
        const double target = share * double(total);
        // Move up while the next boundary is at least as close.
        while (l < mLayers) {
            const std::uint64_t next = below + count[static_cast<std::size_t>(l)];
            if (double(below) >= target ||
                std::abs(double(next) - target) > std::abs(double(below) - target))
                break;
            below = next;
            ++l;
        }
        mFirst[r] = l;
    }
    const int firstMine = mFirst[me], endMine = mFirst[me + 1];

    // Keep what stays, send what left this slab (nothing to send when all hold everything).
    std::vector<std::uint32_t> keep;
    keep.reserve(end - begin);
    std::vector<std::vector<std::uint32_t>> leaving(static_cast<std::size_t>(processes));
    for (std::size_t i = begin; i < end; ++i) {
        const int at = layer[i - begin];
        if (at >= firstMine && at < endMine)
            keep.push_back(static_cast<std::uint32_t>(i));
        else if (!mReplicated)
            leaving[static_cast<std::size_t>(ownerOf(at))].push_back(static_cast<std::uint32_t>(i));
    }
    std::vector<std::string> out(static_cast<std::size_t>(processes));
    if (!mReplicated)
        for (int r = 0; r < processes; ++r)
            if (!leaving[static_cast<std::size_t>(r)].empty())
                packIndices(f, leaving[static_cast<std::size_t>(r)], false,
                            out[static_cast<std::size_t>(r)]);
    // In place: keep is increasing and keep[k] >= k.
    forEachArray(f, false, [&](auto& array) {
        for (std::size_t k = 0; k < keep.size(); ++k) array[k] = array[keep[k]];
    });
    f.resize(keep.size());
    if (!mReplicated) {
        const std::vector<std::string> in = mProcesses.exchange(out);
        for (const std::string& message : in)
            unpackAppend(message, false, f);
    }

    // The owned particles by cell and id; the grid's layer ranges are then theirs.
    std::vector<std::uint32_t> order;
    grid.sort(f.x, order, &f.id);
    forEachArray(f, false, [&](auto& array) {
        std::decay_t<decltype(array)> sorted(array.size());
        for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = array[order[i]];
        array.swap(sorted);
    });
    const std::size_t owned = f.size();

    // The halo: to every other process with a slab, the owned layers next to it.
    for (auto& ranges : mSendTo) ranges.clear();
    for (auto& ranges : mReceiveFrom) ranges.clear();
    std::fill(out.begin(), out.end(), std::string());
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> sendOwned(
        static_cast<std::size_t>(processes));
    for (int r = 0; r < processes; ++r) {
        if (r == me || mFirst[r] == mFirst[r + 1])
            continue;
        for (const int next : {mFirst[r] - 1, mFirst[r + 1]}) {
            if (next < firstMine || next >= endMine)
                continue;
            const std::size_t b = grid.layerBegin(next), e = grid.layerBegin(next + 1);
            packRange(f, b, e, false, out[static_cast<std::size_t>(r)]);
            sendOwned[static_cast<std::size_t>(r)].emplace_back(b, e);
        }
    }
    const std::vector<std::string> in = mProcesses.exchange(out);
    const bool hasSlab = firstMine < endMine;
    const int lowOwner = hasSlab && firstMine > 0 ? ownerOf(firstMine - 1) : -1;
    const int highOwner = hasSlab && endMine < mLayers ? ownerOf(endMine) : -1;
    for (int r = 0; r < processes; ++r)
        if (!in[static_cast<std::size_t>(r)].empty() && r != lowOwner && r != highOwner)
            throw std::logic_error("Slabs: process " + std::to_string(r) +
                                   " sent a halo that is not this one's");
    static const std::string none;
    const std::string& lowerMessage = lowOwner >= 0 ? in[static_cast<std::size_t>(lowOwner)] : none;
    const std::string& upperMessage =
        highOwner >= 0 ? in[static_cast<std::size_t>(highOwner)] : none;
    const std::size_t lower = countIn(lowerMessage, false, f);
    const std::size_t upper = countIn(upperMessage, false, f);

    // [lower halo | owned | upper halo]
    f.resize(lower + owned + upper);
    if (lower > 0)
        forEachArray(f, false, [&](auto& array) {
            std::copy_backward(array.begin(), array.begin() + static_cast<std::ptrdiff_t>(owned),
                               array.begin() + static_cast<std::ptrdiff_t>(lower + owned));
        });
    unpackAt(lowerMessage, false, f, 0);
    unpackAt(upperMessage, false, f, lower + owned);
    mOwnBegin = lower;
    mOwnEnd = lower + owned;
    for (int r = 0; r < processes; ++r)
        for (const auto& [b, e] : sendOwned[static_cast<std::size_t>(r)])
            mSendTo[static_cast<std::size_t>(r)].emplace_back(b + mOwnBegin, e + mOwnBegin);
    if (lowOwner >= 0)
        mReceiveFrom[static_cast<std::size_t>(lowOwner)].emplace_back(0, mOwnBegin);
    if (highOwner >= 0)
        mReceiveFrom[static_cast<std::size_t>(highOwner)].emplace_back(mOwnEnd, f.size());
    mReplicated = false;
}

void Slabs::dropHalo(FluidParticles& f) {
    if (mReplicated)
        throw std::logic_error("Slabs::dropHalo before the fluid was distributed");
    forEachArray(f, false, [&](auto& array) {
        std::copy(array.begin() + static_cast<std::ptrdiff_t>(mOwnBegin),
                  array.begin() + static_cast<std::ptrdiff_t>(mOwnEnd), array.begin());
    });
    f.resize(mOwnEnd - mOwnBegin);
    ownAll(f);
}

template <typename T>
void Slabs::refreshField(std::vector<T>& field) const {
    const std::size_t processes = static_cast<std::size_t>(mProcesses.size());
    std::vector<std::string> out(processes);
    for (std::size_t r = 0; r < processes; ++r)
        for (const auto& [b, e] : mSendTo[r]) putBytes(out[r], field.data() + b, e - b);
    const std::vector<std::string> in = mProcesses.exchange(out);
    for (std::size_t r = 0; r < processes; ++r) {
        std::size_t expected = 0, pos = 0;
        for (const auto& [b, e] : mReceiveFrom[r]) expected += e - b;
        if (in[r].size() != expected * sizeof(T))
            throw std::logic_error("Slabs: process " + std::to_string(r) + " sent " +
                                   std::to_string(in[r].size()) + " bytes of halo values for " +
                                   std::to_string(expected));
        for (const auto& [b, e] : mReceiveFrom[r]) {
            if (e > b)
                std::memcpy(static_cast<void*>(field.data() + b), &in[r][pos], (e - b) * sizeof(T));
            pos += (e - b) * sizeof(T);
        }
    }
}

void Slabs::refresh(std::vector<float>& field) const { refreshField(field); }
void Slabs::refresh(std::vector<Vec3>& field) const { refreshField(field); }

FluidParticles Slabs::window(const FluidParticles& f, int axis, const std::vector<double>& from,
                             const std::vector<double>& to) const {
    const std::size_t processes = static_cast<std::size_t>(mProcesses.size());
    if (axis < 0 || axis > 2 || from.size() != processes || to.size() != processes)
        throw std::invalid_argument("Slabs::window: an axis and an interval per process");
    std::vector<std::string> out(processes);
    std::vector<std::uint32_t> picked;
    for (std::size_t r = 0; r < processes; ++r) {
        picked.clear();
        for (std::size_t i = mOwnBegin; i < mOwnEnd; ++i) {
            const double at = f.x[i][axis];
            if (at >= from[r] && at < to[r]) picked.push_back(static_cast<std::uint32_t>(i));
        }
        packIndices(f, picked, true, out[r]);
    }
    FluidParticles held;
    held.carried = f.carried; // the same fields, by name
    held.resize(0);
    for (const std::string& message : mProcesses.exchange(out)) // in rank order
        unpackAppend(message, true, held);
    return held;
}

FluidParticles Slabs::gather(const FluidParticles& f) const {
    std::string mine;
    packRange(f, mOwnBegin, mOwnEnd, true, mine);
    FluidParticles all;
    all.carried = f.carried; // the same fields, by name
    all.resize(0);
    for (const std::string& part : mProcesses.gather(mine)) // empty but on the first
        unpackAppend(part, true, all);
    return all;
}

} // namespace sph
