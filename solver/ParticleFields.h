#pragma once
/// @file ParticleFields.h
/// The registry of per-particle values that live across sub-steps besides position, velocity
/// and id: a pressure solver's warm-start values, and whatever a model adds next. Every
/// field is permuted by the cell sort, compacted when particles leave, zero for particles that
/// enter, and written to and read from the restart state by its name. A model registers its
/// field once and keeps the handle; nothing outside the registry can be reordered by accident.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

/// One field by name, as the restart state holds it.
struct NamedField {
    std::string name;
    std::vector<float> values;
    bool operator==(const NamedField& o) const { return name == o.name && values == o.values; }
};

class ParticleFields {
public:
    /// Adds a float field named @a name, sized like the others; a particle that enters (or
    /// exists when it is added) starts at @a initial. Returns its handle.
    /// @throw std::logic_error when the name is taken.
    std::size_t add(const std::string& name, float initial = 0.0f) {
        for (const NamedField& f : mFields)
            if (f.name == name) throw std::logic_error("particle field '" + name + "' exists");
        mFields.push_back({name, std::vector<float>(mSize, initial)});
        mInitial.push_back(initial);
        return mFields.size() - 1;
    }

    std::size_t count() const { return mFields.size(); }
    std::vector<float>& operator[](std::size_t handle) { return mFields[handle].values; }
    const std::vector<float>& operator[](std::size_t handle) const {
        return mFields[handle].values;
    }
    const std::vector<NamedField>& all() const { return mFields; }

    /// Every field gets @a n values; new ones take the field's initial value.
    void resize(std::size_t n) {
        mSize = n;
        for (std::size_t k = 0; k < mFields.size(); ++k) mFields[k].values.resize(n, mInitial[k]);
    }
    /// Element @a to takes element @a from's values (compaction, to <= from).
    void move(std::size_t from, std::size_t to) {
        for (NamedField& f : mFields) f.values[to] = f.values[from];
    }
    /// values[i] = old values[order[i]] for every field, through @a scratch.
    void permute(const std::vector<std::uint32_t>& order, std::vector<float>& scratch) {
        for (NamedField& f : mFields) {
            scratch.resize(f.values.size());
            for (std::size_t i = 0; i < order.size(); ++i) scratch[i] = f.values[order[i]];
            f.values.swap(scratch);
        }
    }

    /// Takes the values of a restart state of @a n particles: exactly the registered names,
    /// each with n values. @throw std::invalid_argument naming the field that is missing,
    /// unknown or of the wrong length, or holds a non-finite value; nothing changes then.
    void restore(const std::vector<NamedField>& stored, std::size_t n) {
        for (const NamedField& s : stored) {
            bool known = false;
            for (const NamedField& f : mFields) known = known || f.name == s.name;
            if (!known)
                throw std::invalid_argument("the state holds a particle field '" + s.name +
                                            "' that this scene's models do not use");
        }
        std::vector<const NamedField*> matches;
        for (NamedField& f : mFields) {
            const NamedField* match = nullptr;
            for (const NamedField& s : stored)
                if (s.name == f.name) match = &s;
            if (!match)
                throw std::invalid_argument("the state lacks the particle field '" + f.name +
                                            "' that this scene's models need");
            if (match->values.size() != n)
                throw std::invalid_argument("the state's particle field '" + f.name + "' has " +
                                            std::to_string(match->values.size()) +
                                            " values for " + std::to_string(n) +
                                            " particles");
            for (float v : match->values)
                if (!std::isfinite(v))
                    throw std::invalid_argument("the state's particle field '" + f.name +
                                                "' holds non-finite values");
            matches.push_back(match);
        }
        // Only when every field is good: a failed restore changes nothing.
        for (std::size_t k = 0; k < mFields.size(); ++k) mFields[k].values = matches[k]->values;
        mSize = n;
    }

private:
    std::vector<NamedField> mFields;
    std::vector<float> mInitial;
    std::size_t mSize = 0;
};

} // namespace sph
