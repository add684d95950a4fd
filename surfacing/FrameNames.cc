#include "FrameNames.h"

#include "Errors.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace sph::surfacing {

std::string pointsPathFor(const std::string& framePath) {
    const std::filesystem::path f(framePath);
    return (f.parent_path() / "points" / f.filename()).string();
}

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

namespace {

/// A file-name pattern: the text before and after its number, and the number's width
/// (0: any number of digits).
struct Pattern {
    std::string before, after;
    std::size_t width = 0;
};

/// The pattern in @a name, if it has `{}`, `%d` or `%0Nd`.
std::optional<Pattern> patternOf(const std::string& name) {
    Pattern p;
    if (const auto at = name.find("{}"); at != std::string::npos) {
        p.before = name.substr(0, at);
        p.after = name.substr(at + 2);
        return p;
    }
    for (std::size_t at = name.find('%'); at != std::string::npos; at = name.find('%', at + 1)) {
        std::size_t end = at + 1;
        while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end])))
            ++end;
        if (end >= name.size() || name[end] != 'd')
            continue;
        const std::string digits = name.substr(at + 1, end - at - 1);
        p.width = digits.empty() ? 0 : std::stoul(digits);
        p.before = name.substr(0, at);
        p.after = name.substr(end + 1);
        return p;
    }
    return std::nullopt;
}

/// The number in @a name if it matches @a p.
std::optional<long> matchNumber(const Pattern& p, const std::string& name) {
    if (name.size() <= p.before.size() + p.after.size() || name.compare(0, p.before.size(), p.before) != 0 ||
        name.compare(name.size() - p.after.size(), p.after.size(), p.after) != 0)
        return std::nullopt;
    const std::string digits =
        name.substr(p.before.size(), name.size() - p.before.size() - p.after.size());
    if (digits.empty() || digits.size() > 15 || (p.width > 0 && digits.size() != p.width) ||
        !std::all_of(digits.begin(), digits.end(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        return std::nullopt;
    return std::stol(digits);
}

} // namespace

std::vector<std::string> expandFrameArguments(const std::vector<std::string>& arguments) {
    namespace fs = std::filesystem;
    std::vector<std::string> out;
    for (const std::string& arg : arguments) {
        std::error_code ec;
        const fs::path path(arg);
        const std::optional<Pattern> pattern = patternOf(path.filename().string());
        if (!pattern && !fs::is_directory(path, ec)) {
            out.push_back(arg);
            continue;
        }
        const fs::path folder = pattern ? (path.has_parent_path() ? path.parent_path() : fs::path("."))
                                        : path;
        std::vector<std::pair<long, std::string>> found;
        fs::directory_iterator it(folder, ec), end;
        if (ec)
            throw SettingsError(arg, "cannot read the folder " + folder.string() + ": " + ec.message());
        for (; it != end; it.increment(ec)) {
            if (ec)
                throw SettingsError(arg, "cannot read the folder " + folder.string() + ": " +
                                             ec.message());
            const std::string name = it->path().filename().string();
            std::error_code fileEc;
            if (!it->is_regular_file(fileEc))
                continue;
            if (pattern) {
                if (const std::optional<long> n = matchNumber(*pattern, name))
                    found.emplace_back(*n, (pattern && !path.has_parent_path() ? fs::path(name)
                                                                                : folder / name)
                                               .string());
            } else if (it->path().extension() == ".vdb") {
                found.emplace_back(frameNumber(name).value_or(-1), (folder / name).string());
            }
        }
        if (found.empty())
            throw SettingsError(arg, pattern ? "no file matches the pattern"
                                             : "the folder holds no .vdb frame");
        std::sort(found.begin(), found.end());
        for (auto& f : found)
            out.push_back(std::move(f.second));
    }
    return out;
}

} // namespace sph::surfacing
