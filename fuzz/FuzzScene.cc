// libFuzzer target: the scene reader on any text. A scene either reads or fails with a
// SceneError; any other exception, a crash or a sanitizer report is a finding. A scene that
// reads must also survive its own round trip (sceneToJsonText() then readSceneText() gives the
// same text), as SceneReader.h promises.
#include <solver/SceneReader.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "fuzz_scene: %s\n", what.c_str());
    std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::string written;
    try {
        written = sph::sceneToJsonText(sph::readSceneText(text, "fuzz.json"));
    } catch (const sph::SceneError&) {
        return 0;
    } catch (const std::exception& e) {
        finding(std::string("not a SceneError: ") + e.what());
    }
    try {
        const std::string again = sph::sceneToJsonText(sph::readSceneText(written, "fuzz.json"));
        if (again != written)
            finding("the round trip changed the scene:\n" + written + "\n---\n" + again);
    } catch (const std::exception& e) {
        finding(std::string("the scene's own text does not read back: ") + e.what() + "\n" +
                written);
    }
    return 0;
}
