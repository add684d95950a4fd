/// @file OptionText.cc
#include "OptionText.h"

#include "Errors.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace sph::geometry {

std::vector<float> parseNumbers(const std::string& text, const std::string& option,
                                std::size_t minCount, std::size_t maxCount) {
    std::vector<float> values;
    std::size_t begin = 0;
    while (true) {
        const std::size_t comma = text.find(',', begin);
        const std::string part =
            text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
        char* end = nullptr;
        errno = 0;
        const float value = std::strtof(part.c_str(), &end);
        if (part.empty() || *end != '\0' || errno != 0 || !std::isfinite(value)) {
            throw GeometryError(option + ": '" + text + "': '" + part + "' is not a number");
        }
        values.push_back(value);
        if (comma == std::string::npos)
            break;
        begin = comma + 1;
    }
    if (values.size() < minCount || values.size() > maxCount) {
        const std::string count =
            minCount == maxCount ? std::to_string(minCount)
                                 : std::to_string(minCount) + " to " + std::to_string(maxCount);
        throw GeometryError(option + ": '" + text + "' needs " + count +
                          " numbers separated by commas");
    }
    return values;
}

Box parseContainer(const std::string& text, const std::string& option) {
    Box box;
    const bool numbers = text.find(',') != std::string::npos;
    if (numbers) {
        const std::vector<float> v = parseNumbers(text, option, 6, 6);
        box.min = Vec3(v[0], v[1], v[2]);
        box.max = Vec3(v[3], v[4], v[5]);
    } else {
        std::ifstream file(text);
        if (!file)
            throw GeometryError(option + ": " + text + ": cannot open the scene file");
        nlohmann::json scene;
        try {
            file >> scene;
        } catch (const nlohmann::json::exception& e) {
            throw GeometryError(option + ": " + text + ": not JSON: " + e.what());
        }
        auto corner = [&](const char* key) {
            const std::string where = text + ": /container/" + key;
            const nlohmann::json* c = scene.is_object() && scene.contains("container") &&
                                              scene["container"].is_object() &&
                                              scene["container"].contains(key)
                                          ? &scene["container"][key]
                                          : nullptr;
            if (!c)
                throw GeometryError(option + ": " + where + ": missing");
            if (!c->is_array() || c->size() != 3)
                throw GeometryError(option + ": " + where + ": not three numbers");
            Vec3 p;
            for (int a = 0; a < 3; ++a) {
                if (!(*c)[size_t(a)].is_number() ||
                    !std::isfinite((*c)[size_t(a)].get<double>()))
                    throw GeometryError(option + ": " + where + ": not three finite numbers");
                p[a] = (*c)[size_t(a)].get<float>();
            }
            return p;
        };
        box.min = corner("min");
        box.max = corner("max");
    }
    if (!(box.min.array() < box.max.array()).all())
        throw GeometryError(option + ": '" + text + "': the container's min is not below its max "
                                                  "on every axis");
    return box;
}

} // namespace sph::geometry
