#include "Options.h"

#include "Errors.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace sph {
namespace render {

std::pair<int, int> parseSize(const std::string& text, const std::string& option) {
    const size_t x = text.find_first_of("xX");
    const auto parsePart = [&](const std::string& part) {
        char* end = nullptr;
        errno = 0;
        const long value = std::strtol(part.c_str(), &end, 10);
        if (part.empty() || *end != '\0' || errno != 0 || value < 1 || value > 16384) {
            throw RenderError(option + ": '" + text +
                              "' is not a size WIDTHxHEIGHT with both from 1 to 16384");
        }
        return int(value);
    };
    if (x == std::string::npos) {
        throw RenderError(option + ": '" + text + "' is not a size WIDTHxHEIGHT (e.g. 1280x720)");
    }
    return {parsePart(text.substr(0, x)), parsePart(text.substr(x + 1))};
}

std::vector<float> parseNumbers(const std::string& text, const std::string& option, size_t minCount,
                                size_t maxCount) {
    std::vector<float> values;
    size_t begin = 0;
    while (true) {
        const size_t comma = text.find(',', begin);
        const std::string part =
            text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
        char* end = nullptr;
        errno = 0;
        const float value = std::strtof(part.c_str(), &end);
        if (part.empty() || *end != '\0' || errno != 0 || !std::isfinite(value)) {
            throw RenderError(option + ": '" + text + "': '" + part + "' is not a number");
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
        throw RenderError(option + ": '" + text + "' needs " + count +
                          " numbers separated by commas");
    }
    return values;
}

Eigen::Vector3f parseVector3(const std::string& text, const std::string& option) {
    const std::vector<float> v = parseNumbers(text, option, 3, 3);
    return Eigen::Vector3f(v[0], v[1], v[2]);
}

Bounds parseContainer(const std::string& text, const std::string& option) {
    Bounds box;
    const bool numbers = text.find(',') != std::string::npos;
    if (numbers) {
        const std::vector<float> v = parseNumbers(text, option, 6, 6);
        box.min = Eigen::Vector3f(v[0], v[1], v[2]);
        box.max = Eigen::Vector3f(v[3], v[4], v[5]);
    } else {
        std::ifstream file(text);
        if (!file)
            throw RenderError(option + ": " + text + ": cannot open the scene file");
        nlohmann::json scene;
        try {
            file >> scene;
        } catch (const nlohmann::json::exception& e) {
            throw RenderError(option + ": " + text + ": not JSON: " + e.what());
        }
        auto corner = [&](const char* key) {
            const std::string where = text + ": /container/" + key;
            const nlohmann::json* c = scene.is_object() && scene.contains("container") &&
                                              scene["container"].is_object() &&
                                              scene["container"].contains(key)
                                          ? &scene["container"][key]
                                          : nullptr;
            if (!c)
                throw RenderError(option + ": " + where + ": missing");
            if (!c->is_array() || c->size() != 3)
                throw RenderError(option + ": " + where + ": not three numbers");
            Eigen::Vector3f p;
            for (int a = 0; a < 3; ++a) {
                if (!(*c)[size_t(a)].is_number() ||
                    !std::isfinite((*c)[size_t(a)].get<double>()))
                    throw RenderError(option + ": " + where + ": not three finite numbers");
                p[a] = (*c)[size_t(a)].get<float>();
            }
            return p;
        };
        box.min = corner("min");
        box.max = corner("max");
    }
    if (!(box.min.array() < box.max.array()).all())
        throw RenderError(option + ": '" + text + "': the container's min is not below its max "
                                                  "on every axis");
    return box;
}

} // namespace render
} // namespace sph
