#include "Options.h"

#include "Errors.h"

#include <geometry/Errors.h>
#include <geometry/OptionText.h>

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
    try {
        return geometry::parseNumbers(text, option, minCount, maxCount);
    } catch (const geometry::GeometryError& e) {
        throw RenderError(e.what());
    }
}

Eigen::Vector3f parseVector3(const std::string& text, const std::string& option) {
    const std::vector<float> v = parseNumbers(text, option, 3, 3);
    return Eigen::Vector3f(v[0], v[1], v[2]);
}

Bounds parseContainer(const std::string& text, const std::string& option) {
    try {
        const Box b = geometry::parseContainer(text, option);
        Bounds box;
        box.min = b.min;
        box.max = b.max;
        return box;
    } catch (const geometry::GeometryError& e) {
        throw RenderError(e.what());
    }
}

} // namespace render
} // namespace sph
