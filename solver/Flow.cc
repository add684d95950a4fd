#include "Flow.h"

#include "StepContext.h"

#include <geometry/Solid.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sph {

NozzleFrame nozzleFrame(const Source& s) {
    NozzleFrame f;
    f.normal = s.direction.normalized();
    Vec3 along = s.widthDirection;
    along -= f.normal * f.normal.dot(along);
    if (!(along.norm() > 1e-6f)) {
        // The coordinate axis least aligned with the normal, projected into the plane.
        int axis = 0;
        for (int a = 1; a < 3; ++a)
            if (std::abs(f.normal[a]) < std::abs(f.normal[axis]))
                axis = a;
        along = Vec3::Unit(axis) - f.normal * f.normal[axis];
    }
    f.u = along.normalized();
    f.w = f.normal.cross(f.u);
    return f;
}

std::vector<Vec3> nozzlePoints(const Source& s, float d) {
    const NozzleFrame f = nozzleFrame(s);
    std::vector<Vec3> out;
    if (s.kind == Source::Kind::Disc) {
        const long reach = static_cast<long>(std::floor(s.radius / d));
        const double r2 = double(s.radius) * s.radius;
        for (long j = -reach; j <= reach; ++j)
            for (long i = -reach; i <= reach; ++i)
                if ((double(i) * i + double(j) * j) * d * d <= r2)
                    out.push_back(s.center + f.u * (i * d) + f.w * (j * d));
        return out;
    }
    const long nu = std::max(1L, std::lround(s.width / d));
    const long nw = std::max(1L, std::lround(s.height / d));
    for (long j = 0; j < nw; ++j)
        for (long i = 0; i < nu; ++i)
            out.push_back(s.center + f.u * ((i - 0.5f * (nu - 1)) * d) +
                          f.w * ((j - 0.5f * (nw - 1)) * d));
    return out;
}

double emissionSpeed(const Source& s, float d) {
    if (s.speed > 0.0f)
        return s.speed;
    const double n = static_cast<double>(nozzlePoints(s, d).size());
    return s.flowRate / (n * double(d) * d);
}

namespace {

/// layersEmitted() with the time between layers, d / speed, given.
long long layersBy(const Source& s, double perLayer, double t) {
    const double due = (t - s.startTime) / perLayer - 0.5;
    if (!(due >= 0.0))
        return 0;
    long long k = static_cast<long long>(std::floor(due)) + 1;
    if (std::isfinite(s.endTime)) {
        // Entered before the end: k + 1/2 < (end - start) / perLayer.
        const double window = (double(s.endTime) - s.startTime) / perLayer - 0.5;
        k = std::min(k, static_cast<long long>(std::max(0.0, std::ceil(window))));
    }
    return k;
}

} // namespace

long long layersEmitted(const Source& s, float d, double t) {
    // Layer k enters at start + (k + 1/2) d / speed, so that by any time the emitted volume
    // is the flow rate times the time to within half a layer.
    return layersBy(s, d / emissionSpeed(s, d), t);
}

double estimateEmittedParticles(const Scene& scene, double duration) {
    double n = 0.0;
    for (const Source& s : scene.sources)
        n += double(nozzlePoints(s, scene.particleSpacing).size()) *
             double(layersEmitted(s, scene.particleSpacing, duration));
    return n;
}

ParticleFlow::ParticleFlow(const Scene& scene)
    : mContainer(scene.container), mOpen(scene.openFaces), mSpacing(scene.particleSpacing),
      mActive(scene.particleCountChanges()) {
    const float d = scene.particleSpacing;
    for (const Source& s : scene.sources) {
        const double speed = emissionSpeed(s, d);
        mNozzles.push_back({s, nozzlePoints(s, d),
                            Vec3(nozzleFrame(s).normal * static_cast<float>(speed)), d / speed});
    }
    for (const Sink& s : scene.sinks) {
        geometry::SolidPtr solid = solidOf(s.shape);
        const Box bounds = solid->bounds();
        mSinks.push_back({std::move(solid), bounds, s.shape.kind == Shape::Kind::Box, s.startTime,
                          s.endTime});
    }
}

std::size_t ParticleFlow::remove(FluidParticles& f, double t) const {
    if (!mActive)
        return 0;
    const Box& c = mContainer;
    std::vector<const Drain*> sinks;
    for (const Drain& s : mSinks)
        if (s.start <= t && t < s.end)
            sinks.push_back(&s);
    auto open = [this](int axis, int side) { return mOpen[2 * axis + side]; };
    std::vector<char> gone(f.size(), 0);
    forEachParticle(f.size(), [&](std::size_t i) {
        const Vec3& x = f.x[i];
        for (int a = 0; a < 3; ++a)
            if ((x[a] < c.min[a] && open(a, 0)) || (x[a] > c.max[a] && open(a, 1))) {
                gone[i] = 1;
                return;
            }
        for (const Drain* s : sinks)
            if (s->bounds.contains(x) && (s->box || s->solid->inside(x))) {
                gone[i] = 1;
                return;
            }
    });
    const std::size_t removed = static_cast<std::size_t>(std::count(gone.begin(), gone.end(), 1));
    if (removed == 0)
        return 0;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (gone[i])
            continue;
        f.x[kept] = f.x[i];
        f.v[kept] = f.v[i];
        f.id[kept] = f.id[i];
        f.carried.move(i, kept);
        ++kept;
    }
    f.resize(kept);
    return removed;
}

bool ParticleFlow::emits(double before, double after) const {
    for (const Nozzle& nozzle : mNozzles)
        if (layersBy(nozzle.source, nozzle.perLayer, after) >
            layersBy(nozzle.source, nozzle.perLayer, before))
            return true;
    return false;
}

std::size_t ParticleFlow::emit(FluidParticles& f, double before, double after,
                               const std::vector<geometry::SolidPtr>& obstacles,
                               std::uint32_t& nextId,
                               const std::function<void(std::vector<std::uint64_t>&)>& combine,
                               bool append) const {
    const float d = mSpacing;
    const Box& c = mContainer;
    const float minGap2 = 0.5625f * d * d; // (3/4 d)^2
    const float half = 0.499f * d;         // the initial fluid's distance from walls (Sampling.cc)
    std::size_t added = 0;
    for (const Nozzle& nozzle : mNozzles) {
        const long long first = layersBy(nozzle.source, nozzle.perLayer, before);
        const long long last = layersBy(nozzle.source, nozzle.perLayer, after);
        if (last <= first)
            continue;
        // The new points, where each layer's emission has carried it by `after`.
        std::vector<Vec3> fresh;
        Box reach{Vec3::Constant(std::numeric_limits<float>::max()),
                  Vec3::Constant(-std::numeric_limits<float>::max())};
        const double perLayer = nozzle.perLayer;
        for (long long k = first; k < last; ++k) {
            const double entered = nozzle.source.startTime + (double(k) + 0.5) * perLayer;
            const Vec3 offset = nozzle.velocity * static_cast<float>(after - entered);
            for (const Vec3& p : nozzle.points) {
                const Vec3 x = p + offset;
                fresh.push_back(x);
                reach.min = reach.min.cwiseMin(x);
                reach.max = reach.max.cwiseMax(x);
            }
        }
        // The fluid particles near them, found in one pass over the fluid.
        const Box near = reach.expanded(d);
        std::vector<char> close(f.size(), 0);
        forEachParticle(f.size(), [&](std::size_t i) { close[i] = near.contains(f.x[i]); });
        std::vector<Vec3> neighbours;
        for (std::size_t i = 0; i < f.size(); ++i)
            if (close[i])
                neighbours.push_back(f.x[i]);
        std::vector<Box> obstacleReach;
        for (const geometry::SolidPtr& o : obstacles)
            obstacleReach.push_back(o->bounds().expanded(half));
        // Which points the fluid blocks (on several processes, any process's particles).
        std::vector<std::uint64_t> crowded(fresh.size(), 0);
        for (std::size_t k = 0; k < fresh.size(); ++k)
            for (const Vec3& y : neighbours)
                crowded[k] = crowded[k] || (fresh[k] - y).squaredNorm() < minGap2;
        if (combine)
            combine(crowded);
        if (append) {
            f.x.reserve(f.size() + fresh.size());
            f.v.reserve(f.size() + fresh.size());
            f.id.reserve(f.size() + fresh.size());
        }
        for (std::size_t k = 0; k < fresh.size(); ++k) {
            const Vec3& x = fresh[k];
            // As the initial fluid: at least (about) half a spacing from a closed wall and
            // from an obstacle, so that no particle starts against the boundary's first layer.
            bool blocked = crowded[k] != 0;
            for (int a = 0; a < 3; ++a) {
                blocked = blocked || x[a] <= c.min[a] || x[a] >= c.max[a] ||
                          (!mOpen[2 * a] && x[a] - c.min[a] < half) ||
                          (!mOpen[2 * a + 1] && c.max[a] - x[a] < half);
            }
            if (blocked)
                continue;
            for (std::size_t o = 0; o < obstacles.size(); ++o)
                blocked = blocked || (obstacleReach[o].contains(x) &&
                                      obstacles[o]->bandedDistance(x, 2 * half) < half);
            // Nor into an active sink, which would take it before anyone saw it.
            for (const Drain& s : mSinks)
                blocked = blocked || (s.start <= after && after < s.end && s.bounds.contains(x) &&
                                      (s.box || s.solid->inside(x)));
            if (blocked)
                continue;
            if (nextId == std::numeric_limits<std::uint32_t>::max())
                throw std::overflow_error("the sources have emitted 2^32 - 1 particles; the "
                                          "particle ids have run out");
            if (append) {
                const std::size_t i = f.size();
                f.resize(i + 1);
                f.x[i] = x;
                f.v[i] = nozzle.velocity;
                f.id[i] = nextId;
            }
            ++nextId;
            ++added;
        }
    }
    return added;
}

} // namespace sph
