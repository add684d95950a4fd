#include "FrameNames.h"

#include "Errors.h"

#include <cctype>
#include <filesystem>

namespace sph::surfacing {

std::string meshPathFor(const std::string& framePath, const std::string& outDir,
                        MeshFormat format) {
    const std::filesystem::path stem = std::filesystem::path(framePath).stem();
    return (std::filesystem::path(outDir) / stem).string() + extension(format);
}

std::optional<long> frameNumber(const std::string& framePath) {
    const std::string stem = std::filesystem::path(framePath).stem().string();
    std::size_t end = stem.size();
    while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1])))
        --end;
    if (end == 0)
        return std::nullopt;
    std::size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1])))
        --begin;
    const std::string digits = stem.substr(begin, end - begin);
    if (digits.size() > 15)
        return std::nullopt;
    return std::stol(digits);
}

FrameRange parseFrameRange(const std::string& text) {
    auto number = [&](const std::string& s) {
        if (s.empty() || s.size() > 15) {
            throw SettingsError("", "--frames '" + text + "': expected A-B or A");
        }
        for (char c : s) {
            if (!std::isdigit(static_cast<unsigned char>(c))) {
                throw SettingsError("", "--frames '" + text + "': expected A-B or A");
            }
        }
        return std::stol(s);
    };
    const std::size_t dash = text.find('-');
    FrameRange range;
    if (dash == std::string::npos) {
        range.first = range.last = number(text);
    } else {
        range.first = number(text.substr(0, dash));
        range.last = number(text.substr(dash + 1));
    }
    if (range.first > range.last) {
        throw SettingsError("", "--frames '" + text + "': first frame after last");
    }
    return range;
}

std::vector<std::size_t> selectFrames(const std::vector<std::string>& framePaths,
                                      const std::optional<FrameRange>& range) {
    std::vector<std::size_t> selected;
    for (std::size_t i = 0; i < framePaths.size(); ++i) {
        const long n = frameNumber(framePaths[i]).value_or(long(i));
        if (!range || (n >= range->first && n <= range->last))
            selected.push_back(i);
    }
    return selected;
}

} // namespace sph::surfacing
