#pragma once
/// @file Types.h  The vector and box types every stage shares (geometry is the bottom layer).

#include <Eigen/Core>
#include <Eigen/Geometry> // cross products

#include <limits>

namespace sph {

using Vec3 = Eigen::Vector3f;

/// An axis-aligned box; with min > max on some axis it is empty.
struct Box {
    Vec3 min = Vec3::Zero();
    Vec3 max = Vec3::Zero();

    /// A box that contains nothing and grows with add().
    static Box empty() {
        const float big = std::numeric_limits<float>::max();
        return {Vec3::Constant(big), Vec3::Constant(-big)};
    }
    bool isEmpty() const { return (min.array() > max.array()).any(); }
    void add(const Vec3& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    void add(const Box& b) {
        if (!b.isEmpty()) {
            add(b.min);
            add(b.max);
        }
    }
    /// Grown by @a margin on every side.
    Box expanded(float margin) const {
        return {min - Vec3::Constant(margin), max + Vec3::Constant(margin)};
    }
    /// Whether @a p lies in the closed box.
    bool contains(const Vec3& p) const {
        return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
    }
    /// Whether @a b lies in the closed box.
    bool contains(const Box& b) const { return contains(b.min) && contains(b.max); }
};

} // namespace sph
