#include "Slabs.h"

#include <cstring>
#include <stdexcept>

namespace sph {
namespace {

/// Particles as bytes: x, v, id, [rho,] then each carried field, 4 bytes each.
class Writer {
public:
    explicit Writer(std::string& out) : mOut(out) {}
    template <typename T>
    void put(const T& value) {
        const std::size_t at = mOut.size();
        mOut.resize(at + sizeof(T));
        std::memcpy(&mOut[at], &value, sizeof(T));
    }

private:
    std::string& mOut;
};

class Reader {
public:
    explicit Reader(const std::string& in) : mIn(in) {}
    template <typename T>
    T get() {
        if (mAt + sizeof(T) > mIn.size())
            throw std::runtime_error("Slabs: a message from another process is cut short");
        T value;
        std::memcpy(static_cast<void*>(&value), &mIn[mAt], sizeof(T));
        mAt += sizeof(T);
        return value;
    }
    bool done() const { return mAt == mIn.size(); }

private:
    const std::string& mIn;
    std::size_t mAt = 0;
};

/// The per-particle arrays that travel with a particle, as plain vectors.
struct Records {
    std::vector<Vec3> x, v;
    std::vector<float> rho;
    std::vector<std::uint32_t> id;
    std::vector<std::vector<float>> carried;

    explicit Records(std::size_t fields) : carried(fields) {}
    std::size_t size() const { return x.size(); }

    void append(const FluidParticles& f, std::size_t i, bool withDensity) {
        x.push_back(f.x[i]);
        v.push_back(f.v[i]);
        if (withDensity)
            rho.push_back(f.rho[i]);
        id.push_back(f.id[i]);
        for (std::size_t k = 0; k < carried.size(); ++k)
            carried[k].push_back(f.carried[k][i]);
    }
    void append(const Records& o) {
        x.insert(x.end(), o.x.begin(), o.x.end());
        v.insert(v.end(), o.v.begin(), o.v.end());
        rho.insert(rho.end(), o.rho.begin(), o.rho.end());
        id.insert(id.end(), o.id.begin(), o.id.end());
        for (std::size_t k = 0; k < carried.size(); ++k)
            carried[k].insert(carried[k].end(), o.carried[k].begin(), o.carried[k].end());
    }
    /// Replaces @a f's particles with these (a, p and n sized, not set).
    void into(FluidParticles& f) {
        f.resize(size());
        f.x.swap(x);
        f.v.swap(v);
        if (!rho.empty())
            f.rho.swap(rho);
        f.id.swap(id);
        for (std::size_t k = 0; k < carried.size(); ++k)
            f.carried[k].swap(carried[k]);
    }
};

void pack(const FluidParticles& f, std::size_t begin, std::size_t end, bool withDensity,
          std::string& out) {
    Writer w(out);
    const std::size_t fields = f.carried.count();
    for (std::size_t i = begin; i < end; ++i) {
        w.put(f.x[i]);
        w.put(f.v[i]);
        if (withDensity)
            w.put(f.rho[i]);
        w.put(f.id[i]);
        for (std::size_t k = 0; k < fields; ++k)
            w.put(f.carried[k][i]);
    }
}

void unpack(const std::string& in, bool withDensity, Records& into) {
    Reader r(in);
    while (!r.done()) {
        into.x.push_back(r.get<Vec3>());
        into.v.push_back(r.get<Vec3>());
        if (withDensity)
            into.rho.push_back(r.get<float>());
        into.id.push_back(r.get<std::uint32_t>());
        for (std::vector<float>& field : into.carried)
            field.push_back(r.get<float>());
    }
}

} // namespace

Slabs::Slabs(const cluster::Processes& processes, int layers)
    : mProcesses(processes), mLayers(layers), mFirst(processes.size() + 1, 0),
      mSendTo(processes.size()), mReceiveFrom(processes.size()) {
    if (layers < 1)
        throw std::invalid_argument("Slabs: no layers to split");
    mFirst.back() = layers;
}

int Slabs::ownerOf(int layer) const {
    for (int r = 0; r < mProcesses.size(); ++r)
        if (layer >= mFirst[r] && layer < mFirst[r + 1])
            return r;
    throw std::logic_error("Slabs: layer " + std::to_string(layer) + " has no owner");
}

void Slabs::distribute(FluidParticles& f, NeighborGrid& grid) {
    const int me = mProcesses.rank(), processes = mProcesses.size();
    const std::size_t fields = f.carried.count();
    // The particles this process holds as its own: the last owned range, or all of them.
    const std::size_t begin = mReplicated ? 0 : mOwnBegin;
    const std::size_t end = mReplicated ? f.size() : mOwnEnd;
    std::vector<int> layer(end - begin);
    std::vector<std::uint64_t> count(static_cast<std::size_t>(mLayers), 0);
    for (std::size_t i = begin; i < end; ++i) {
        layer[i - begin] = grid.layerOf(f.x[i]);
        ++count[static_cast<std::size_t>(layer[i - begin])];
    }
    if (!mReplicated)
        count = mProcesses.sum(count);
    // Process r's slab starts at the first layer with r / N of the particles below it.
    std::uint64_t total = 0;
    for (std::uint64_t c : count) total += c;
    mTotal = static_cast<std::size_t>(total);
    std::uint64_t below = 0;
    int l = 0;
    for (int r = 1; r < processes; ++r) {
        while (l < mLayers && below * std::uint64_t(processes) < std::uint64_t(r) * total)
            below += count[static_cast<std::size_t>(l++)];
        mFirst[r] = l;
    }
    const int firstMine = mFirst[me], endMine = mFirst[me + 1];

    // Keep what stays, send what left this slab (nothing to send when all hold everything).
    Records own(fields);
    std::vector<std::string> out(static_cast<std::size_t>(processes));
    for (std::size_t i = begin; i < end; ++i) {
        const int at = layer[i - begin];
        if (at >= firstMine && at < endMine) {
            own.append(f, i, false);
        } else if (!mReplicated) {
            pack(f, i, i + 1, false, out[static_cast<std::size_t>(ownerOf(at))]);
        }
    }
    if (!mReplicated) {
        const std::vector<std::string> in = mProcesses.exchange(out);
        for (const std::string& message : in)
            unpack(message, false, own);
    }
    own.into(f);

    // The owned particles by cell and id; the grid's layer ranges are then theirs.
    std::vector<std::uint32_t> order;
    grid.sort(f.x, order, &f.id);
    {
        Records sorted(fields);
        for (std::uint32_t i : order) sorted.append(f, i, false);
        sorted.into(f);
    }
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
            pack(f, b, e, false, out[static_cast<std::size_t>(r)]);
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
    Records lower(fields), upper(fields);
    if (lowOwner >= 0)
        unpack(in[static_cast<std::size_t>(lowOwner)], false, lower);
    if (highOwner >= 0)
        unpack(in[static_cast<std::size_t>(highOwner)], false, upper);

    // [lower halo | owned | upper halo]
    Records all(fields);
    all.append(lower);
    {
        Records mine(fields);
        for (std::size_t i = 0; i < owned; ++i) mine.append(f, i, false);
        all.append(mine);
    }
    all.append(upper);
    all.into(f);
    mOwnBegin = lower.size();
    mOwnEnd = mOwnBegin + owned;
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
    Records own(f.carried.count());
    for (std::size_t i = mOwnBegin; i < mOwnEnd; ++i) own.append(f, i, false);
    own.into(f);
    ownAll(f);
}

template <typename T>
void Slabs::refreshField(std::vector<T>& field) const {
    const std::size_t processes = static_cast<std::size_t>(mProcesses.size());
    std::vector<std::string> out(processes);
    for (std::size_t r = 0; r < processes; ++r) {
        Writer w(out[r]);
        for (const auto& [b, e] : mSendTo[r])
            for (std::size_t i = b; i < e; ++i) w.put(field[i]);
    }
    const std::vector<std::string> in = mProcesses.exchange(out);
    for (std::size_t r = 0; r < processes; ++r) {
        Reader reader(in[r]);
        for (const auto& [b, e] : mReceiveFrom[r])
            for (std::size_t i = b; i < e; ++i) field[i] = reader.template get<T>();
        if (!reader.done())
            throw std::logic_error("Slabs: process " + std::to_string(r) +
                                   " sent more halo values than this one holds");
    }
}

void Slabs::refresh(std::vector<float>& field) const { refreshField(field); }
void Slabs::refresh(std::vector<Vec3>& field) const { refreshField(field); }

FluidParticles Slabs::gather(const FluidParticles& f) const {
    std::string mine;
    pack(f, mOwnBegin, mOwnEnd, true, mine);
    const std::vector<std::string> parts = mProcesses.gather(mine);
    FluidParticles all;
    all.carried = f.carried; // the same fields, by name
    Records records(f.carried.count());
    for (const std::string& part : parts)
        unpack(part, true, records);
    records.into(all);
    return all;
}

} // namespace sph
